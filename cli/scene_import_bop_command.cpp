// `ksmc scene import-bop [SCENE_DIR] [--scene-gt F ...] --image ID -o OUT.scene.json`: one image
// of a BOP scene as a scene file (scene/datasets/bop_import.hpp, docs/scene-import-bop.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "cli/commands.hpp"
#include "scene/datasets/bop_import.hpp"
#include "scene/datasets/bop_import_results.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kImportBopCommand = "ksmc scene import-bop";

struct ImportBopArgs {
  std::string scene_dir;
  std::string scene_gt, scene_camera, scene_gt_info, models_info, camera;
  std::string output_path;
  std::string image_size;
  bool from_lowest = false;
  std::vector<double> transform;  // 12 numbers: R row-major, t (m)
  scene::BopImportOptions options;
  // --results (a pose estimator's BOP CSV)
  std::string results;
  bool gt = false;
  bool all_images = false;
  scene::BopResultsOptions results_options;
};

// A file of the BOP layout under the scene folder, when it exists and was not given.
void default_path(std::string& path, const std::string& dir, const std::string& rel,
                  bool required) {
  namespace fs = std::filesystem;
  if (!path.empty() || dir.empty()) return;
  const fs::path p = fs::path(dir) / rel;
  std::error_code ec;
  if (required || fs::exists(p, ec)) path = p.lexically_normal().string();
}

// Checks what CLI11 cannot; returns an error message or empty.
std::string check_args(ImportBopArgs& a) {
  const bool results = !a.results.empty();
  if (!results && (a.gt || a.all_images))
    return std::string(a.gt ? "--gt" : "--all-images") + " needs --results FILE.csv";
  if (a.all_images && !a.options.image_id.empty()) return "--all-images and --image: give one";
  if (a.all_images && a.output_path.empty()) return "--all-images needs -o DIR";
  // With --results the ground truth is read only for the labels (--gt).
  if (!results || a.gt) default_path(a.scene_gt, a.scene_dir, "scene_gt.json", true);
  if (results && !a.gt && !a.scene_gt.empty())
    return "--scene-gt with --results: add --gt to label the estimates with it";
  default_path(a.scene_camera, a.scene_dir, "scene_camera.json", false);
  default_path(a.scene_gt_info, a.scene_dir, "scene_gt_info.json", false);
  default_path(a.models_info, a.scene_dir, "../../models/models_info.json", true);
  default_path(a.camera, a.scene_dir, "../../camera.json", false);
  if (a.scene_gt.empty() && (!results || a.gt))
    return "no scene_gt.json: give SCENE_DIR or --scene-gt";
  if (a.models_info.empty()) return "no models_info.json: give SCENE_DIR or --models-info";
  if (a.from_lowest && !a.transform.empty())
    return "--table-from-lowest and --table-transform: give one";
  if (a.from_lowest) a.options.table = scene::BopTableSource::Lowest;
  if (!a.transform.empty()) {
    if (a.transform.size() != 12)
      return fmt::format("--table-transform: expected 12 numbers (R row-major, t in m), got {}",
                         a.transform.size());
    const auto& m = a.transform;
    scene::Pose T = scene::Pose::Identity();
    T.linear() << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
    T.translation() << m[9], m[10], m[11];
    a.options.table = scene::BopTableSource::Given;
    a.options.T_sensor_table = T;
  }
  if (!a.image_size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.image_size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
        w <= 0 || h <= 0)
      return "--image-size: expected WIDTHxHEIGHT (e.g. 640x480), got '" + a.image_size + "'";
    a.options.width = w;
    a.options.height = h;
  }
  if (const std::string bad = a.options.validate(); !bad.empty()) return "invalid option: " + bad;
  return {};
}

// The given BOP file a message starts with (the longest), or empty.
std::string file_of(const ImportBopArgs& a, const std::string& text) {
  std::string best;
  for (const std::string* p :
       {&a.scene_gt, &a.scene_camera, &a.scene_gt_info, &a.models_info, &a.camera, &a.results})
    if (!p->empty() && text.rfind(*p, 0) == 0 && p->size() > best.size()) best = *p;
  return best;
}

// A message of the importer in the located form (docs/errors.md): `FILE: error: PATH: msg`,
// `FILE:LINE:COL: error: msg`, else `ksmc scene import-bop: error: msg`.
void print_located(const ImportBopArgs& a, const std::string& text, bool warning) {
  const std::string file = file_of(a, text);
  if (!warning) return print_file_error(kImportBopCommand, file, text);
  if (file.empty() || text.compare(file.size(), 2, ": ") != 0)
    return print_warning(kImportBopCommand, text);
  std::cerr << file << ": warning: " << text.substr(file.size() + 2) << '\n' << std::flush;
}

/// The images of the results to import: --image, the only one, or all (--all-images).
std::vector<long long> chosen_images(const ImportBopArgs& a,
                                     const std::vector<scene::BopEstimate>& rows) {
  std::set<long long> scenes, images;
  for (const auto& r : rows) scenes.insert(r.scene_id), images.insert(r.im_id);
  if (scenes.size() > 1)
    throw scene::SceneError(fmt::format(
        "{}: rows of {} scenes (scene_id {} ...): the BOP files are one scene's; give its rows",
        a.results, scenes.size(), *scenes.begin()));
  if (!a.options.image_id.empty()) {
    long long id = -1;
    const std::string& s = a.options.image_id;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
    if (ec != std::errc() || p != s.data() + s.size())
      throw scene::SceneError("--image: expected an im_id (a number), got '" + s + "'");
    if (!images.count(id))
      throw scene::SceneError(fmt::format("{}: no rows for im_id {}", a.results, id));
    return {id};
  }
  if (a.all_images) return {images.begin(), images.end()};
  if (images.size() != 1)
    throw scene::SceneError(fmt::format(
        "{}: rows of {} images: choose one with --image or import all with --all-images -o DIR",
        a.results, images.size()));
  return {*images.begin()};
}

/// Writes the files into a fresh temporary folder beside `dir` (which must not exist or be
/// empty), then renames it to `dir`. Error message or empty.
std::string write_folder(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec);
  if (fs::exists(target, ec) && (!fs::is_directory(target, ec) || !fs::is_empty(target, ec)))
    return dir + ": exists and is not an empty folder";
  if (!fs::is_directory(target.parent_path(), ec))
    return dir + ": parent folder " + target.parent_path().string() + " does not exist";
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-import");
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec)) return dir + ": cannot create a temporary folder beside it";
  for (const auto& [name, text] : files) {
    std::ofstream f(tmp / name, std::ios::binary);
    f << text;
    f.close();
    if (!f) {
      fs::remove_all(tmp, ec);
      return dir + ": cannot write " + name;
    }
  }
  if (fs::exists(target, ec)) fs::remove(target, ec);
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    return dir + ": cannot rename the temporary folder";
  }
  return {};
}

int run_import_results(ImportBopArgs& a) {
  std::vector<std::pair<std::string, std::string>> outputs;  // file name, text
  std::vector<std::string> summaries, warnings;
  try {
    scene::BopFiles files;
    files.scene_gt = scene::read_bop_file(a.scene_gt);
    files.models_info = scene::read_bop_file(a.models_info);
    files.scene_camera = scene::read_bop_file(a.scene_camera);
    files.scene_gt_info = scene::read_bop_file(a.scene_gt_info);
    files.camera = scene::read_bop_file(a.camera);
    const auto rows = scene::read_bop_results(scene::read_bop_file(a.results));
    for (long long im : chosen_images(a, rows)) {
      std::vector<scene::BopEstimate> mine;
      for (const auto& r : rows)
        if (r.im_id == im) mine.push_back(r);
      scene::BopResultsOptions o = a.results_options;
      o.import = a.options;
      o.import.image_id = std::to_string(im);
      scene::BopImport imported = scene::import_bop_results(files, a.results, mine, o);
      std::string text = scene::scene_to_json(imported.scene);
      (void)scene::parse_scene(text, a.output_path.empty() ? "-" : a.output_path);
      for (auto& w : imported.warnings) warnings.push_back(std::move(w));
      summaries.push_back(fmt::format(
          "imported image {}: {} estimates as {} objects ({} with hypotheses), {}; table from {}",
          im, imported.instances, imported.scene.objects.size(),
          std::count_if(imported.scene.objects.begin(), imported.scene.objects.end(),
                        [](const scene::SceneObject& x) { return !x.hypotheses.empty(); }),
          imported.scene.has_camera ? "with camera" : "no camera", imported.table_source));
      if (!imported.labels_summary.empty()) summaries.back() += "\n  " + imported.labels_summary;
      outputs.emplace_back(fmt::format("im_{:06d}.scene.json", im), std::move(text));
    }
  } catch (const scene::SceneError& e) {
    print_located(a, e.what(), false);
    return kBadInput;
  }
  for (const auto& w : warnings) print_located(a, w, true);
  if (a.all_images) {
    if (const std::string err = write_folder(a.output_path, outputs); !err.empty()) {
      print_error(kImportBopCommand, err);
      return kBadInput;
    }
  } else if (a.output_path.empty()) {
    std::cout << outputs[0].second << std::flush;
    return kOk;
  } else if (const std::string err = write_file_atomically(a.output_path, outputs[0].second);
             !err.empty()) {
    print_error(kImportBopCommand, err);
    return kBadInput;
  }
  for (const auto& s : summaries) std::cout << s << "\n";
  std::cout << std::flush;
  return kOk;
}

int run_import_bop(ImportBopArgs& a) {
  if (const std::string bad = check_args(a); !bad.empty()) {
    print_error(kImportBopCommand, bad);
    return kBadInput;
  }
  for (const std::string* p :
       {&a.scene_gt, &a.scene_camera, &a.scene_gt_info, &a.models_info, &a.camera, &a.results}) {
    if (p->empty()) continue;
    if (std::string bad = unreadable_file(*p); !bad.empty()) {
      print_error(kImportBopCommand, bad);
      return kBadInput;
    }
  }
  if (!a.results.empty()) return run_import_results(a);
  scene::BopImport imported;
  std::string text;
  try {
    scene::BopFiles files;
    files.scene_gt = scene::read_bop_file(a.scene_gt);
    files.models_info = scene::read_bop_file(a.models_info);
    files.scene_camera = scene::read_bop_file(a.scene_camera);
    files.scene_gt_info = scene::read_bop_file(a.scene_gt_info);
    files.camera = scene::read_bop_file(a.camera);
    imported = scene::import_bop(files, a.options);
    text = scene::scene_to_json(imported.scene);
    // What is written must load: a check of the importer, not of the input.
    (void)scene::parse_scene(text, a.output_path.empty() ? "-" : a.output_path);
  } catch (const scene::SceneError& e) {
    print_located(a, e.what(), false);
    return kBadInput;
  }
  for (const auto& w : imported.warnings) print_located(a, w, true);
  if (a.output_path.empty()) {
    std::cout << text << std::flush;
    return kOk;
  }
  if (const std::string err = write_file_atomically(a.output_path, text); !err.empty()) {
    print_error(kImportBopCommand, err);
    return kBadInput;
  }
  const auto& t = imported.scene.table;
  std::cout << fmt::format(
                   "imported image {}: {} of {} instances as objects, {}; table from {}, half "
                   "extents {:.3f} x {:.3f} x {:.3f} m\n",
                   imported.image_id, imported.scene.objects.size(), imported.instances,
                   imported.scene.has_camera ? "with camera" : "no camera", imported.table_source,
                   t.half_extents.x(), t.half_extents.y(), t.half_extents.z())
            << std::flush;
  return kOk;
}

}  // namespace

void add_scene_import_bop_command(CLI::App& scene_app, Runner& run) {
  auto a = std::make_shared<ImportBopArgs>();
  auto* cmd =
      scene_app.add_subcommand("import-bop",
                               "Import one image of a BOP scene (scene_gt.json, scene_camera.json, "
                               "models_info.json) as a scene file");
  cmd->add_option("scene_dir", a->scene_dir,
                  "BOP scene folder DATASET/SPLIT/SCENE_ID: its scene_gt.json, scene_camera.json, "
                  "scene_gt_info.json and DATASET/models/models_info.json, DATASET/camera.json "
                  "unless given below");
  cmd->add_option("--scene-gt", a->scene_gt, "scene_gt.json");
  cmd->add_option("--scene-camera", a->scene_camera, "scene_camera.json");
  cmd->add_option("--scene-gt-info", a->scene_gt_info, "scene_gt_info.json (visibility)");
  cmd->add_option("--models-info", a->models_info, "models_info.json");
  cmd->add_option("--camera", a->camera, "The dataset's camera.json (image size)");
  cmd->add_option("--image", a->options.image_id,
                  "Image id (a key of scene_gt.json); default: the only image");
  cmd->add_option("-o,--output", a->output_path,
                  "Write the scene here (atomically) instead of to stdout");
  cmd->add_flag("--table-from-lowest", a->from_lowest,
                "Put the table plane under the lowest object (normal: world z, or the box axis "
                "most objects share) instead of at world z = 0");
  cmd->add_option("--table-transform", a->transform,
                  "The table frame in the camera frame: 12 numbers, R (row-major) then t in m");
  cmd->add_option("--table-margin", a->options.table_margin_m,
                  "How far the table reaches beyond the objects (m)")
      ->capture_default_str();
  cmd->add_option("--table-half-thickness", a->options.table_half_thickness_m,
                  "Half thickness of the table box (m)")
      ->capture_default_str();
  cmd->add_option("--min-visib-fract", a->options.min_visib_fract,
                  "Leave out instances less visible than this (scene_gt_info.json visib_fract)")
      ->capture_default_str();
  cmd->add_flag("--skip-unboxable", a->options.skip_unboxable,
                "Leave out (with a warning) instances whose model has no box in models_info.json");
  cmd->add_option("--image-size", a->image_size,
                  "WIDTHxHEIGHT when neither scene_camera.json nor camera.json gives it");
  cmd->add_option("--results", a->results,
                  "A pose estimator's BOP results CSV (scene_id,im_id,obj_id,score,R,t,time): "
                  "its estimates become the objects, with scores; near duplicates of one obj_id "
                  "become hypotheses (docs/scene-import-bop.md)");
  cmd->add_flag("--gt", a->gt,
                "With --results: label the estimates with the ground truth (scene_gt.json) as "
                "false / hidden / support for scene eval");
  cmd->add_flag("--all-images", a->all_images,
                "With --results: every image of the CSV, as -o DIR/im_NNNNNN.scene.json");
  cmd->add_option("--min-score", a->results_options.min_score,
                  "With --results: leave out estimates scored below this")
      ->capture_default_str();
  cmd->callback([&run, a] { run = [a] { return run_import_bop(*a); }; });
}

}  // namespace ksmc::cli
