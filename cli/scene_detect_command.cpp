// `ksmc scene detect --calib CALIB --db DB -o SCENE.json`: object poses from a stereo pair or an
// RGB-D image (scene/imaging/detect.hpp, the paper's Algorithm 1) as a version-2 scene file.
// CALIB is a scene file whose `cameras` (and `depth`) describe the rig; its cameras' `image`
// members name the images unless --images does. Nothing is written when an error stops it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/scene_imaging.hpp"
#include "scene/imaging/detect.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/refine_dense.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kDetect = "ksmc scene detect";
namespace fs = std::filesystem;

struct DetectArgs {
  std::string calib, db, output, debug_dir, depth;
  std::vector<std::string> images;
  bool table_from_calib = false;
  bool timing = false;
  std::string final_refine = "dense";
  std::string keypoint_noise = "measured";
  double outlier_gate = 3.0;
  bool no_table_check = false;
  std::string verify = "on";
  bool no_verify_refine = false;
  scene::DetectOptions options;
};

/// `path` as the output scene file should name it: relative to the scene's folder.
std::string relative_to(const std::string& path, const std::string& scene_file) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  const fs::path base = fs::absolute(scene_file, ec).parent_path();
  const fs::path rel = abs.lexically_relative(base);
  return rel.empty() ? abs.string() : rel.string();
}

int run_detect(DetectArgs& a) {
  auto error = [](const std::string& e) {
    print_error(kDetect, e);
    return kBadInput;
  };
  a.options.table_check = !a.no_table_check;
  if (a.verify != "on" && a.verify != "off")
    return error(fmt::format("--verify: expected on or off, got '{}'", a.verify));
  a.options.verify = a.verify == "on";
  a.options.verify_refine = !a.no_verify_refine;
  if (auto bad = a.options.validate(); !bad.empty()) return error("invalid option: " + bad);
  if (a.final_refine != "dense" && a.final_refine != "keypoints")
    return error(
        fmt::format("--final-refine: expected dense or keypoints, got '{}'", a.final_refine));
  if (a.keypoint_noise != "measured" && a.keypoint_noise != "calib")
    return error(
        fmt::format("--keypoint-noise: expected measured or calib, got '{}'", a.keypoint_noise));
  if (!(a.outlier_gate >= 0))
    return error(fmt::format("--outlier-gate: expected a number >= 0, got {}", a.outlier_gate));
  for (const auto* p : {&a.calib, &a.db})
    if (auto bad = unreadable_file(*p); !bad.empty()) return error(bad);
  if (!a.debug_dir.empty())
    if (auto bad = check_new_folder(a.debug_dir); !bad.empty()) return error("--debug: " + bad);
  scene::DetectInput in;
  try {
    in.rig = scene::load_scene(a.calib);
  } catch (const scene::SceneError& e) {
    print_file_error(kDetect, a.calib, e.what());
    return kBadInput;
  }
  // The images: --images, else the calibration's camera images (relative to it).
  std::vector<std::string> paths = a.images;
  const std::size_t want = in.rig.depth ? 1 : in.rig.num_cameras();
  if (paths.empty())
    for (std::size_t c = 0; c < want && c < in.rig.num_cameras(); ++c) {
      const std::string& im = in.rig.camera_at(c).image;
      if (im.empty())
        return error(fmt::format("{}: camera '{}' names no image: give the images with --images",
                                 a.calib, in.rig.camera_at(c).id));
      paths.push_back(fs::path(im).is_relative() ? (fs::path(a.calib).parent_path() / im).string()
                                                 : im);
    }
  std::string depth_path = a.depth;
  if (in.rig.depth && depth_path.empty() && !paths.empty()) {
    const fs::path p(paths[0]);
    depth_path = (p.parent_path() / (p.stem().string() + "_depth.png")).string();
  }
  if (!in.rig.depth && !a.depth.empty())
    return error("--depth: the calibration has no `depth` section (not an RGB-D camera)");
  try {
    for (const auto& p : paths) {
      if (auto bad = unreadable_file(p); !bad.empty()) return error(bad);
      in.colour.push_back(scene::read_colour_image(p));
    }
    if (in.rig.depth) {
      if (auto bad = unreadable_file(depth_path); !bad.empty())
        return error(bad + " (the depth image; give it with --depth)");
      in.depth = scene::read_depth_image(depth_path);
    }
    if (auto bad = scene::check_detect_input(in); !bad.empty()) return error(a.calib + ": " + bad);
    const auto start = std::chrono::steady_clock::now();
    // The textures are read for hypothesis verification only.
    const scene::ObjectDb db = scene::load_object_db(a.db, /*textures=*/a.options.verify);
    if (db.objects.empty()) return error(a.db + ": the database has no objects");
    if (db.num_keypoints() < 2) return error(a.db + ": the database has no keypoints");
    const auto t0 = std::chrono::steady_clock::now();
    scene::Detection det = scene::detect_objects(in, db, a.options);
    if (a.timing) {
      std::cerr << fmt::format("{}: timing: database load {:.3f} s", kDetect,
                               std::chrono::duration<double>(t0 - start).count());
      for (const auto& [name, sec] : det.step_seconds)
        std::cerr << fmt::format(", {} {:.3f} s", name, sec);
      std::cerr << "\n";
    }
    for (const auto& w : det.warnings) std::cerr << kDetect << ": warning: " << w << "\n";
    if (!det.has_table) {
      if (!a.table_from_calib)
        return error(fmt::format(
            "cannot find the table plane ({} 3D points off the objects, at least {} needed); "
            "--table-from-calib takes the calibration's table",
            det.table_points, a.options.table_min_points));
    }
    if (a.table_from_calib) {
      det.T_sensor_table = in.rig.table.T_sensor_table;
      det.table_half_extents = in.rig.table.half_extents;
    }
    std::vector<std::string> rel;
    for (const auto& p : paths) rel.push_back(relative_to(p, a.output));
    scene::DenseRefineOptions refine;
    refine.enabled = a.final_refine == "dense";
    refine.depth_scale = a.options.depth_scale;
    refine.measure_keypoint_noise = a.keypoint_noise == "measured";
    refine.outlier_gate = a.outlier_gate;
    const auto t1 = std::chrono::steady_clock::now();
    const scene::Scene out = scene::detection_scene(det, in, db, rel, refine);
    if (a.timing)
      std::cerr << fmt::format(
          "{}: timing: final pose fit ({}) {:.3f} s\n", kDetect, a.final_refine,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    if (!a.debug_dir.empty()) {
      std::vector<std::pair<std::string, std::string>> files;
      for (auto& [name, png] : scene::debug_pictures(det, in, db))
        files.emplace_back(name, std::string(png.begin(), png.end()));
      if (auto bad = write_folder(a.debug_dir, files); !bad.empty()) return error(bad);
    }
    if (auto bad = write_file_atomically(a.output, scene::scene_to_json(out)); !bad.empty())
      return error(bad);
    std::size_t alternatives = 0, ratio_matches = 0;
    for (const auto& c : det.correspondences) ratio_matches += c.guided ? 0 : 1;
    for (const auto& o : det.objects) alternatives += o.hypotheses.size() - 1;
    std::cout << fmt::format(
        "detected {} object(s) ({} other hypotheses) from {} keypoints, {} stereo matches, {} "
        "database matches; table from {} of {} points; wrote {}\n",
        det.objects.size(), alternatives, det.keypoints[0].size() + det.keypoints[1].size(),
        det.stereo_matches.size(), ratio_matches, a.table_from_calib ? 0 : det.table_inliers,
        det.table_points, a.output);
  } catch (const scene::ImagingError& e) {
    return error(e.what());
  }
  return kOk;
}

}  // namespace

void add_scene_detect_command(CLI::App& scene_app, Runner& run) {
  auto a = std::make_shared<DetectArgs>();
  auto* cmd = scene_app.add_subcommand(
      "detect",
      "Estimate object poses from stereo or RGB-D images (SIFT, the paper's Algorithm 1) and "
      "write a scene file");
  cmd->add_option("--calib", a->calib,
                  "Scene file whose cameras (stereo pair, or one camera with `depth`) describe "
                  "the rig; `scene render` writes one")
      ->required();
  cmd->add_option("--db", a->db, "Object database (scene model)")->required();
  cmd->add_option("-o,--output", a->output, "Scene file to write (version 2)")->required();
  cmd->add_option("--images", a->images,
                  "Left and right images (stereo) or the colour image (RGB-D); default: the "
                  "calibration's camera images");
  cmd->add_option("--depth", a->depth,
                  "RGB-D: 16-bit depth PNG registered to the colour image (default: "
                  "<colour stem>_depth.png beside it)");
  cmd->add_option("--depth-scale", a->options.depth_scale, "Metres per depth unit")
      ->capture_default_str();
  cmd->add_option("--debug", a->debug_dir,
                  "Write the pose-estimation pictures (stereo matches, database matches, "
                  "hypotheses) into this new folder");
  auto& o = a->options;
  cmd->add_option("--seed", o.seed, "Seed of the triple draws and RANSAC")->capture_default_str();
  cmd->add_option("--iterations", o.iterations, "Triples drawn per database object")
      ->capture_default_str();
  cmd->add_option("--min-inliers", o.min_inliers, "Inliers a pose hypothesis needs")
      ->capture_default_str();
  cmd->add_option("--index-trees", o.index_trees,
                  "KD-trees of the FLANN index over the database's descriptors")
      ->capture_default_str();
  cmd->add_option("--index-checks", o.index_checks, "Leaves FLANN visits per query")
      ->capture_default_str();
  cmd->add_option("--sift-contrast", o.sift_contrast,
                  "SIFT's contrast threshold in the images (lower: more keypoints)")
      ->capture_default_str();
  cmd->add_option("--min-score", o.min_score,
                  "Score (fraction of the box's 3D points that match) a detection with fewer than "
                  "2 x min-inliers inliers needs")
      ->capture_default_str();
  cmd->add_option("--seed-inliers", o.seed_inliers,
                  "Inliers a pose cluster needs to be tried by guided matching")
      ->capture_default_str();
  cmd->add_option("--guided-factor", o.guided_factor,
                  "Guided matching: descriptor distance at most this times the distance to the "
                  "nearest database descriptor")
      ->capture_default_str();
  cmd->add_option("--knn-candidates", o.knn_candidates,
                  "Also match a 3D point to every face point among the first N database "
                  "neighbours of its left or right keypoint (0: ratio test only)")
      ->capture_default_str();
  cmd->add_option("--knn-factor", o.knn_factor,
                  "Such neighbours are at most this times the nearest one's descriptor distance")
      ->capture_default_str();
  cmd->add_flag("--no-table-check", a->no_table_check,
                "Keep hypotheses whose box centre is below a first fit of the table plane");
  cmd->add_option("--max-see-through-stereo", o.max_see_through_stereo,
                  "Stereo: drop a hypothesis when more than this fraction of the stereo points "
                  "seen through its box lie 2 cm behind it (1: off)")
      ->capture_default_str();
  cmd->add_option("--verify", a->verify,
                  "Hypothesis verification: on (a hypothesis with too few keypoint inliers is "
                  "accepted when its faces' textures drawn at its pose correlate with the image) "
                  "or off")
      ->capture_default_str();
  cmd->add_option("--verify-min-inliers", o.verify_min_inliers,
                  "Guided inliers a hypothesis needs to be verified")
      ->capture_default_str();
  cmd->add_option("--verify-min-similarity", o.verify_min_similarity,
                  "Similarity (zero-mean NCC of the visible faces' textures with the image) a "
                  "verified hypothesis needs")
      ->capture_default_str();
  cmd->add_option("--verify-min-depth-agree", o.verify_min_depth_agree,
                  "RGB-D: fraction of a verified box's pixels whose depth is within 1 cm of it")
      ->capture_default_str();
  cmd->add_option("--verify-min-pixels", o.verify_min_pixels,
                  "Face pixels (all views) the similarity of a verified hypothesis needs")
      ->capture_default_str();
  cmd->add_option("--verify-reject-below", o.verify_reject_below,
                  "Drop a keypoint detection with fewer than 2 x min-inliers inliers whose "
                  "similarity with the image is below this (-1: never)")
      ->capture_default_str();
  cmd->add_flag("--no-verify-refine", a->no_verify_refine,
                "Score a hypothesis at its keypoint pose, without refining it first");
  cmd->add_option("--inlier-m", o.inlier_m, "Inlier distance of a match to a pose, metres")
      ->capture_default_str();
  cmd->add_option("--ratio", o.db_ratio, "Lowe's ratio for database matches")
      ->capture_default_str();
  cmd->add_option("--final-refine", a->final_refine,
                  "Final pose fit: dense (keypoints and the box faces' planes against the depth "
                  "image or the stereo pair's grey values) or keypoints (the keypoints alone)")
      ->capture_default_str();
  cmd->add_option("--keypoint-noise", a->keypoint_noise,
                  "Keypoint sigma of the final fit and the scene file: measured (the residuals' "
                  "noise at the refined poses, the views' common part counted once, when above "
                  "the calibration's) or calib (the calibration's)")
      ->capture_default_str();
  cmd->add_option("--outlier-gate", a->outlier_gate,
                  "Leave out of the scene file each keypoint more than this many sigmas from its "
                  "projection at the final pose in some camera (at least 6 kept; 0: keep all)")
      ->capture_default_str();
  cmd->add_flag("--timing", a->timing, "Print the wall-clock time of each step (stderr)");
  cmd->add_flag("--table-from-calib", a->table_from_calib,
                "Take the table from the calibration file instead of fitting a plane");
  cmd->callback([&run, a] { run = [a] { return run_detect(*a); }; });
}

}  // namespace ksmc::cli
