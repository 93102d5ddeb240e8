// `ksmc scene render SCENE --db DB -o DIR`: the scene drawn into its cameras
// (scene/imaging/render.hpp). DIR gets one PNG per camera (<camera id>.png), the depth image of
// an RGB-D camera (<camera id>_depth.png, 16-bit millimetres), calib.json (the scene's cameras,
// depth section and table, with the image files: the `--calib` of `scene detect`) and
// render.json (per object: the database object that textured it and how much of it camera 0
// sees). Written into a temporary folder, then renamed: an error leaves nothing.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/scene_imaging.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/render.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kRender = "ksmc scene render";

struct RenderArgs {
  std::string scene_path, db_path, output;
  scene::RenderOptions options;
};

std::string as_string(const std::vector<unsigned char>& bytes) {
  return {bytes.begin(), bytes.end()};
}

int run_render(RenderArgs& a) {
  auto error = [](const std::string& e) {
    print_error(kRender, e);
    return kBadInput;
  };
  if (auto bad = a.options.validate(); !bad.empty()) return error("invalid option: " + bad);
  for (const auto* p : {&a.scene_path, &a.db_path})
    if (auto bad = unreadable_file(*p); !bad.empty()) return error(bad);
  if (auto bad = check_new_folder(a.output); !bad.empty()) return error(bad);
  scene::Scene s;
  try {
    s = scene::load_scene(a.scene_path);
  } catch (const scene::SceneError& e) {
    print_file_error(kRender, a.scene_path, e.what());
    return kBadInput;
  }
  try {
    const scene::ObjectDb db = scene::load_object_db(a.db_path);
    const scene::Rendering r = scene::render_scene(s, db, a.options);
    std::vector<std::pair<std::string, std::string>> files;
    scene::Scene calib = s;
    calib.version = 2;
    calib.objects.clear();
    calib.ground_truth.reset();
    calib.warnings.clear();
    calib.provenance_json =
        nlohmann::json{{"generator", "ksmc scene render"}, {"scene", a.scene_path}}.dump();
    nlohmann::json views = nlohmann::json::array();
    for (std::size_t c = 0; c < r.views.size(); ++c) {
      const auto& v = r.views[c];
      const std::string name = v.camera_id + ".png";
      files.emplace_back(name, as_string(scene::encode_colour_png(v.colour)));
      (c == 0 ? calib.camera : calib.other_cameras[c - 1]).image = name;
      nlohmann::json view = {{"camera", v.camera_id}, {"image", name}};
      if (!v.depth.empty()) {
        const std::string dname = v.camera_id + "_depth.png";
        files.emplace_back(dname, as_string(scene::encode_depth_png(v.depth)));
        view["depth"] = dname;
        view["depth_scale_m"] = 0.001;
      }
      views.push_back(view);
    }
    nlohmann::json objects = nlohmann::json::array();
    std::size_t untextured = 0;
    for (const auto& v : r.visibility) {
      objects.push_back(
          {{"id", v.id},
           {"db_object",
            v.db_object >= 0
                ? nlohmann::json(db.objects[static_cast<std::size_t>(v.db_object)].name)
                : nlohmann::json()},
           {"visible_fraction", v.fraction()},
           {"visible_px", v.visible_px}});
      untextured += v.db_object < 0 ? 1 : 0;
    }
    files.emplace_back("calib.json", scene::scene_to_json(calib));
    files.emplace_back("render.json", nlohmann::json{{"scene", a.scene_path},
                                                     {"seed", a.options.seed},
                                                     {"supersample", a.options.supersample},
                                                     {"views", views},
                                                     {"objects", objects}}
                                              .dump(2) +
                                          "\n");
    if (auto bad = write_folder(a.output, files); !bad.empty()) return error(bad);
    std::cout << fmt::format("rendered {} camera(s), {} object(s) to {}\n", r.views.size(),
                             r.visibility.size(), a.output);
    if (untextured > 0)
      std::cerr << fmt::format(
          "{}: warning: {} object(s) have no database object (none named by their class or id): "
          "drawn untextured\n",
          kRender, untextured);
  } catch (const scene::ImagingError& e) {
    return error(e.what());
  }
  return kOk;
}

}  // namespace

void add_scene_render_command(CLI::App& scene_app, Runner& run) {
  auto a = std::make_shared<RenderArgs>();
  auto* cmd = scene_app.add_subcommand(
      "render", "Render a scene's textured boxes into its cameras (stereo pair or RGB-D)");
  cmd->add_option("scene", a->scene_path, "Scene file (.scene.json) with a camera rig")->required();
  cmd->add_option("--db", a->db_path, "Object database (scene model) with the face textures")
      ->required();
  cmd->add_option("-o,--output", a->output, "Output folder (must not exist or be empty)")
      ->required();
  auto& o = a->options;
  cmd->add_option("--seed", o.seed, "Seed of the table, backdrop and noise")->capture_default_str();
  cmd->add_option("--noise", o.noise_sigma, "Pixel noise std. dev., grey levels")
      ->capture_default_str();
  cmd->add_option("--blur", o.blur_sigma, "Gaussian blur sigma, pixels")->capture_default_str();
  cmd->add_option("--supersample", o.supersample, "Rays per pixel along each axis (1..4)")
      ->capture_default_str();
  cmd->add_flag("!--no-depth-noise", o.depth_noise, "RGB-D: exact depths (no c0 + c2 z^2 noise)");
  cmd->callback([&run, a] { run = [a] { return run_render(*a); }; });
}

}  // namespace ksmc::cli
