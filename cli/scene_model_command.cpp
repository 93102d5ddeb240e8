// `ksmc scene model`: an object database (scene/imaging/object_db.hpp, docs/scene-detect.md)
// from face images, a JSON list of objects, or the boxes of a scene file with procedural
// textures.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/scene_imaging.hpp"
#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/db_views.hpp"
#include "scene/imaging/descriptor_index.hpp"
#include "scene/imaging/detect.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/object_db.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kModel = "ksmc scene model";
namespace fs = std::filesystem;
using nlohmann::json;

struct ModelArgs {
  std::string spec;
  std::string from_scene;
  std::string output;
  std::string name, cls;
  std::vector<double> half_extents;
  std::vector<std::string> faces;  // FACE=FILE
  std::int64_t procedural = -1;
  double px_per_mm = 1.0;
  std::string views = "rendered";
  scene::DbViewOptions view_options;
  scene::ModelOptions options;
};

/// One object description before its keypoints are computed.
struct ObjectSpec {
  std::string name, cls;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  std::array<std::string, 6> face_files;
  std::int64_t procedural = -1;
  std::string where;  // for messages
};

scene::DbObject build(const ObjectSpec& s, const scene::ModelOptions& o, bool rendered,
                      const scene::DbViewOptions& views) {
  std::array<cv::Mat, 6> tex;
  if (s.procedural >= 0)
    tex = scene::procedural_faces(s.half, static_cast<std::uint64_t>(s.procedural), o.px_per_m);
  for (int f = 0; f < scene::kBoxFaces; ++f)
    if (!s.face_files[f].empty()) tex[f] = scene::read_colour_image(s.face_files[f]);
  bool any = false;
  for (const auto& t : tex) any = any || !t.empty();
  if (!any)
    throw scene::ImagingError(s.where +
                              ": no face image and no procedural seed: nothing to "
                              "take keypoints from");
  scene::DbObject obj = scene::make_db_object(s.name, s.cls, s.half, tex, o);
  if (rendered) scene::add_rendered_view_keypoints(obj, o, views);
  return obj;
}

std::vector<ObjectSpec> read_spec(const std::string& path) {
  std::ifstream in(path);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw scene::ImagingError(path + ": " + e.what());
  }
  const fs::path dir = fs::path(path).parent_path();
  if (!j.is_object() || !j.contains("objects") || !j["objects"].is_array())
    throw scene::ImagingError(path + ": expected {\"objects\": [...]}");
  std::vector<ObjectSpec> out;
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const json& o = j["objects"][i];
    ObjectSpec s;
    s.where = fmt::format("{}: objects[{}]", path, i);
    if (!o.is_object()) throw scene::ImagingError(s.where + ": expected an object");
    for (const auto& [key, value] : o.items())
      if (key != "name" && key != "class" && key != "half_extents" && key != "faces" &&
          key != "procedural")
        throw scene::ImagingError(s.where + "." + key + ": unknown member");
    if (!o.contains("name") || !o["name"].is_string())
      throw scene::ImagingError(s.where + ".name: expected a string");
    s.name = o["name"];
    s.cls = o.contains("class") && o["class"].is_string() ? o["class"].get<std::string>() : s.name;
    const json& h = o.value("half_extents", json());
    if (!h.is_array() || h.size() != 3 || !h[0].is_number() || !h[1].is_number() ||
        !h[2].is_number())
      throw scene::ImagingError(s.where + ".half_extents: expected 3 numbers (metres)");
    s.half = {h[0].get<double>(), h[1].get<double>(), h[2].get<double>()};
    if (o.contains("faces")) {
      if (!o["faces"].is_object())
        throw scene::ImagingError(s.where + ".faces: expected {\"+x\": \"image.png\", ...}");
      for (const auto& [face, file] : o["faces"].items()) {
        const int f = scene::box_face_index(face);
        if (f < 0 || !file.is_string())
          throw scene::ImagingError(s.where + ".faces." + face +
                                    ": expected a face +x, -x, +y, -y, +z, -z and a file name");
        s.face_files[f] = (dir / file.get<std::string>()).string();
      }
    }
    if (o.contains("procedural")) {
      if (!o["procedural"].is_number_unsigned())
        throw scene::ImagingError(s.where + ".procedural: expected a seed (a whole number >= 0)");
      s.procedural = o["procedural"].get<std::int64_t>();
    }
    out.push_back(std::move(s));
  }
  return out;
}

int run_model(ModelArgs& a) {
  auto error = [](const std::string& e) {
    print_error(kModel, e);
    return kBadInput;
  };
  const int sources =
      (!a.spec.empty() ? 1 : 0) + (!a.from_scene.empty() ? 1 : 0) + (!a.name.empty() ? 1 : 0);
  if (sources != 1)
    return error(
        "give one of: a SPEC.json, --from-scene SCENE (with --procedural SEED), or "
        "--name with --half-extents and --face/--procedural");
  if (!(a.px_per_mm > 0 && a.px_per_mm <= 20)) return error("--px-per-mm: expected 0 < r <= 20");
  if (a.options.max_keypoints_per_face < 1) return error("--max-keypoints: expected >= 1");
  if (!(a.options.sift_contrast > 0 && a.options.sift_contrast < 1))
    return error("--sift-contrast: expected 0 < c < 1");
  a.options.px_per_m = a.px_per_mm * 1000.0;
  if (a.views != "textures" && a.views != "rendered" && a.views != "both")
    return error("--views: expected textures, rendered or both, got '" + a.views + "'");
  a.options.texture_views = a.views != "rendered";
  if (a.view_options.azimuths < 1 || a.view_options.azimuths > 64)
    return error("--view-azimuths: expected 1..64");
  for (const double e : a.view_options.elevations_deg)
    if (!(e > 0 && e < 90)) return error("--view-elevations: expected degrees between 0 and 90");
  for (const double d : a.view_options.distances_m)
    if (!(d > 0.05 && d <= 20)) return error("--view-distances: expected metres, 0.05 < d <= 20");
  if (a.view_options.elevations_deg.empty() || a.view_options.distances_m.empty())
    return error("--view-elevations and --view-distances: expected at least one value");
  if (!(a.view_options.focal_px >= 50 && a.view_options.focal_px <= 20000))
    return error("--view-focal: expected 50..20000 pixels");
  std::vector<ObjectSpec> specs;
  try {
    if (!a.spec.empty()) {
      if (auto bad = unreadable_file(a.spec); !bad.empty()) return error(bad);
      specs = read_spec(a.spec);
    } else if (!a.from_scene.empty()) {
      if (auto bad = unreadable_file(a.from_scene); !bad.empty()) return error(bad);
      if (a.procedural < 0) return error("--from-scene needs --procedural SEED");
      const scene::Scene s = scene::load_scene(a.from_scene);
      // One object per scene object, named by its id, so that `scene render` finds it.
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        ObjectSpec o;
        o.name = s.objects[i].id;
        o.cls = s.objects[i].cls;
        o.half = s.objects[i].half_extents;
        o.procedural = a.procedural * 1000 + static_cast<std::int64_t>(i);
        o.where = fmt::format("{}: objects[{}]", a.from_scene, i);
        specs.push_back(o);
      }
    } else {
      if (a.half_extents.size() != 3) return error("--half-extents: expected X,Y,Z (metres)");
      ObjectSpec o;
      o.name = a.name;
      o.cls = a.cls.empty() ? a.name : a.cls;
      o.half = {a.half_extents[0], a.half_extents[1], a.half_extents[2]};
      o.procedural = a.procedural;
      o.where = "object '" + a.name + "'";
      for (const std::string& f : a.faces) {
        const auto eq = f.find('=');
        const int face = eq == std::string::npos ? -1 : scene::box_face_index(f.substr(0, eq));
        if (face < 0)
          return error(
              "--face: expected FACE=IMAGE with FACE one of +x, -x, +y, -y, +z, -z, got '" + f +
              "'");
        o.face_files[face] = f.substr(eq + 1);
        if (auto bad = unreadable_file(o.face_files[face]); !bad.empty()) return error(bad);
      }
      specs.push_back(o);
    }
    if (specs.empty()) return error("no objects to put into the database");
    scene::ObjectDb db;
    for (const auto& s : specs) {
      if (db.find(s.name) >= 0) return error(s.where + ": duplicate name '" + s.name + "'");
      db.objects.push_back(build(s, a.options, a.views != "textures", a.view_options));
    }
    if (db.num_keypoints() == 0)
      return error("no face texture has a SIFT keypoint: the database would be empty");
    // A binary database keeps the descriptor index, so that `scene detect` need not build it.
    if (fs::path(a.output).extension() == ".ksdb")
      scene::add_saved_index(db, scene::DetectOptions{}.index_trees, 1);
    scene::save_object_db(db, a.output);
    std::cout << fmt::format("wrote {} object(s), {} keypoints to {}\n", db.objects.size(),
                             db.num_keypoints(), a.output);
    for (const auto& o : db.objects)
      if (o.num_keypoints() < 20)
        std::cerr << fmt::format("{}: warning: object '{}' has only {} keypoints\n", kModel, o.name,
                                 o.num_keypoints());
  } catch (const scene::SceneError& e) {
    print_file_error(kModel, a.from_scene, e.what());
    return kBadInput;
  } catch (const scene::ImagingError& e) {
    return error(e.what());
  }
  return kOk;
}

}  // namespace

void add_scene_model_command(CLI::App& scene_app, Runner& run) {
  auto a = std::make_shared<ModelArgs>();
  auto* cmd = scene_app.add_subcommand(
      "model", "Build an object database (boxes, face textures, SIFT keypoints) from images");
  cmd->add_option("spec", a->spec,
                  "JSON list of objects: {\"objects\": [{\"name\", \"class\", \"half_extents\", "
                  "\"faces\": {\"+x\": FILE, ...}, \"procedural\": SEED}]}");
  cmd->add_option("-o,--output", a->output, "Database file (.yml.gz)")->required();
  cmd->add_option("--from-scene", a->from_scene,
                  "One object per object of this scene file (named by its id), procedural faces");
  cmd->add_option("--name", a->name, "One object: its name");
  cmd->add_option("--class", a->cls, "One object: its class (default: the name)");
  cmd->add_option("--half-extents", a->half_extents, "One object: half extents X,Y,Z, metres")
      ->delimiter(',');
  cmd->add_option("--face", a->faces, "One object: a face image FACE=FILE (FACE: +x ... -z)");
  cmd->add_option("--procedural", a->procedural,
                  "Seed of procedural textures for the faces without an image");
  cmd->add_option("--max-keypoints", a->options.max_keypoints_per_face,
                  "Keypoints kept per face, the strongest")
      ->capture_default_str();
  cmd->add_option("--sift-contrast", a->options.sift_contrast,
                  "SIFT's contrast threshold in the face views (lower: more keypoints)")
      ->capture_default_str();
  cmd->add_option("--views", a->views, "Database views: textures, rendered or both")
      ->capture_default_str();
  cmd->add_option("--view-azimuths", a->view_options.azimuths,
                  "Rendered views: directions per ring")
      ->capture_default_str();
  cmd->add_option("--view-elevations", a->view_options.elevations_deg,
                  "Rendered views: camera elevations, degrees")
      ->delimiter(',');
  cmd->add_option("--view-distances", a->view_options.distances_m,
                  "Rendered views: camera distances, metres")
      ->delimiter(',');
  cmd->add_option("--view-focal", a->view_options.focal_px,
                  "Rendered views: the camera's focal length, pixels")
      ->capture_default_str();
  cmd->add_option("--px-per-mm", a->px_per_mm, "Resolution of procedural textures")
      ->capture_default_str();
  cmd->callback([&run, a] { run = [a] { return run_model(*a); }; });
}

}  // namespace ksmc::cli
