// `ksmc scene synth --count N --seed S -o DIR`: synthetic labelled table-top scenes
// (scene/datasets/synth.hpp). All scenes are generated in memory, written into a temporary folder
// beside DIR and renamed to DIR, so an error leaves nothing behind.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <string_view>
#include <utility>

#include "cli/commands.hpp"
#include "scene/datasets/synth.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

namespace fs = std::filesystem;

struct SynthFlags {
  std::size_t count = 10;
  std::uint64_t seed = 1;
  std::string output_dir;
  std::string pose_noise;  // "DEG,MM"
  std::string sensor = "mono";
  std::string depth_sigma;  // "C0,C2"
  scene::SynthOptions options;
};

/// Parses "DEG,MM" (two non-negative numbers) into the options; error message or empty.
std::string parse_pose_noise(const std::string& text, scene::SynthOptions& o) {
  const auto comma = text.find(',');
  const std::string bad =
      "--pose-noise: expected DEG,MM (two numbers, e.g. 1,2), got '" + text + "'";
  if (comma == std::string::npos) return bad;
  try {
    std::size_t used_a = 0, used_b = 0;
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    o.pose_noise_deg = std::stod(a, &used_a);
    o.pose_noise_mm = std::stod(b, &used_b);
    if (used_a != a.size() || used_b != b.size()) return bad;
  } catch (const std::exception&) {
    return bad;
  }
  return {};
}

/// SynthOptions::validate names fields; the message names the command's options instead, e.g.
/// "max_base: expected min_base (20)..40, got 15" -> "--max-boxes: expected --min-boxes (20)..40,
/// got 15". Fields without an option keep their name, after "invalid option".
std::string with_flag_names(std::string message) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"min_base", "--min-boxes"},
      {"max_base", "--max-boxes"},
      {"min_objects", "--min-objects"},
      {"max_objects", "--max-objects"},
      {"stack_probability", "--stack-probability"},
      {"stack3_probability", "--stack3-probability"},
      {"lean_probability", "--lean-probability"},
      {"hidden_probability", "--hidden-probability"},
      {"false_probability", "--false-probability"},
      {"tower_probability", "--tower-probability"},
      {"touch_probability", "--touch-probability"},
      {"aframe_probability", "--aframe-probability"},
      {"prop_probability", "--prop-probability"},
      {"outlier_fraction", "--outliers"},
      {"pose_noise_deg", "--pose-noise (degrees)"},
      {"pose_noise_mm", "--pose-noise (mm)"},
      {"keypoint_noise_px", "--keypoint-noise"},
      {"keypoints_per_face", "--keypoints-per-face"},
      {"keypoints_per_object", "--keypoints-per-object"},
      {"image_width, image_height", "--image-width, --image-height"},
      {"focal_px", "--focal-px"}};
  bool renamed = false;
  for (const auto& [field, flag] : kFlags) {
    const std::string name(field);
    for (auto at = message.find(name); at != std::string::npos; at = message.find(name, at)) {
      const bool word_start =
          at == 0 || !(std::isalnum(static_cast<unsigned char>(message[at - 1])) ||
                       message[at - 1] == '_' || message[at - 1] == '-');
      const std::size_t end = at + name.size();
      const bool word_end =
          end == message.size() ||
          !(std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '_');
      if (!word_start || !word_end) {
        at = end;
        continue;
      }
      message.replace(at, name.size(), flag);
      at += std::string_view(flag).size();
      renamed = true;
    }
  }
  return renamed && message.starts_with("--") ? message : "invalid option: " + message;
}

std::string scene_file_name(std::size_t index) {
  return fmt::format("scene_{:04d}.scene.json", index);
}

/// Writes every file into a fresh temporary folder beside `dir`, then renames it to `dir`.
std::string write_set(const std::string& dir, const std::vector<std::string>& names,
                      const std::vector<std::string>& contents) {
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec);
  std::random_device rd;
  fs::path tmp;
  for (int i = 0; i < 100; ++i) {
    tmp = target.parent_path() / fmt::format(".{}.tmp-{:08x}", target.filename().string(), rd());
    if (fs::create_directory(tmp, ec)) break;
    tmp.clear();
  }
  if (tmp.empty()) return dir + ": cannot create a temporary folder beside it";
  auto fail = [&](const std::string& why) {
    fs::remove_all(tmp, ec);
    return why;
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::ofstream f(tmp / names[i], std::ios::binary);
    f << contents[i];
    f.close();
    if (!f) return fail(dir + ": cannot write " + names[i]);
  }
  fs::rename(tmp, target, ec);
  if (ec) return fail(dir + ": cannot rename the temporary folder: " + ec.message());
  return {};
}

int run_synth(SynthFlags& f) {
  auto error = [](const std::string& e) {
    print_error("ksmc scene synth", e);
    return kBadInput;
  };
  if (!f.pose_noise.empty())
    if (auto e = parse_pose_noise(f.pose_noise, f.options); !e.empty()) return error(e);
  if (f.sensor == "mono")
    f.options.sensor = scene::SynthSensor::Mono;
  else if (f.sensor == "stereo")
    f.options.sensor = scene::SynthSensor::Stereo;
  else if (f.sensor == "rgbd")
    f.options.sensor = scene::SynthSensor::Rgbd;
  else
    return error("--sensor: expected mono, stereo or rgbd, got '" + f.sensor + "'");
  if (!f.depth_sigma.empty()) {
    scene::SynthOptions tmp;
    if (!parse_pose_noise(f.depth_sigma, tmp).empty())
      return error("--depth-sigma: expected C0,C2 (two numbers, e.g. 0.0005,0.0014), got '" +
                   f.depth_sigma + "'");
    f.options.depth_c0 = tmp.pose_noise_deg;
    f.options.depth_c2 = tmp.pose_noise_mm;
  }
  if (f.count < 1 || f.count > 100000) return error("--count: expected 1..100000");
  if (auto e = f.options.validate(); !e.empty()) return error(with_flag_names(e));
  if (auto e = check_new_folder(f.output_dir); !e.empty()) return error(e);
  std::vector<std::string> names, contents;
  std::size_t objects = 0, hidden = 0, false_estimates = 0, boards = 0, support = 0;
  for (std::size_t i = 0; i < f.count; ++i) {
    scene::SynthScene s;
    try {
      s = scene::synth_scene(f.options, f.seed, i);
    } catch (const scene::SynthError& e) {
      return error(e.what());
    }
    objects += s.scene.objects.size();
    hidden += s.scene.ground_truth->hidden_ids.size();
    false_estimates += s.scene.ground_truth->false_ids.size();
    support += s.scene.ground_truth->support.size();
    for (auto r : s.roles) boards += r == scene::SynthRole::Board ? 1 : 0;
    names.push_back(scene_file_name(i));
    contents.push_back(scene::scene_to_json(s.scene));
  }
  if (auto e = write_set(f.output_dir, names, contents); !e.empty()) return error(e);
  const auto& o = f.options;
  std::cout << fmt::format(
      "wrote {} scenes to {} (seed {}; pose noise {:g} deg, {:g} mm; keypoint noise {:g} px; "
      "outliers {:g})\n  objects {}, hidden {}, false {}, leaning boards {}, support edges {}\n",
      f.count, f.output_dir, f.seed, o.pose_noise_deg, o.pose_noise_mm, o.keypoint_noise_px,
      o.outlier_fraction, objects, hidden, false_estimates, boards, support);
  if (o.sensor != scene::SynthSensor::Mono)
    std::cout << fmt::format(
        "  sensor {}{}\n", f.sensor,
        o.sensor == scene::SynthSensor::Stereo
            ? fmt::format(", baseline {:g} m", o.baseline_m)
            : fmt::format(", depth sigma {:g} + {:g} z^2 m", o.depth_c0, o.depth_c2));
  return kOk;
}

}  // namespace

void add_scene_synth_command(CLI::App& scene_app, Runner& run) {
  auto flags = std::make_shared<SynthFlags>();
  auto* cmd = scene_app.add_subcommand(
      "synth",
      "Write synthetic labelled table-top scenes (stacks, leaning boards, hidden "
      "objects, false estimates) with ground truth");
  auto& o = flags->options;
  cmd->add_option("-o,--output", flags->output_dir,
                  "Output folder (must not exist or be empty); files scene_NNNN.scene.json")
      ->required();
  cmd->add_option("--count", flags->count, "Number of scenes")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "Seed of the set (scene i depends on seed and i only)")
      ->capture_default_str();
  cmd->add_option("--pose-noise", flags->pose_noise,
                  "Pose noise DEG,MM: std. dev. per axis of rotation (degrees) and translation "
                  "(mm) on the observed poses [1,2]");
  cmd->add_option("--keypoint-noise", o.keypoint_noise_px, "Pixel noise std. dev. on keypoints")
      ->capture_default_str();
  cmd->add_option("--outliers", o.outlier_fraction, "Fraction of keypoints that are outliers")
      ->capture_default_str();
  cmd->add_option("--min-boxes", o.min_base, "Fewest boxes standing on the table")
      ->capture_default_str();
  cmd->add_option("--max-boxes", o.max_base, "Most boxes standing on the table")
      ->capture_default_str();
  cmd->add_option("--stack-probability", o.stack_probability, "A box carries another (per box)")
      ->capture_default_str();
  cmd->add_option("--lean-probability", o.lean_probability, "A board leans on a box (per scene)")
      ->capture_default_str();
  cmd->add_option("--hidden-probability", o.hidden_probability,
                  "A supporter is removed, making a hidden object (per scene)")
      ->capture_default_str();
  cmd->add_option("--false-probability", o.false_probability,
                  "A false estimate is injected (per scene)")
      ->capture_default_str();
  cmd->add_option("--keypoints-per-face", o.keypoints_per_face,
                  "Points sampled per camera-facing face before occlusion")
      ->capture_default_str();
  cmd->add_option("--keypoints-per-object", o.keypoints_per_object,
                  "Keep at most this many keypoints an object, a random subset (0: all)")
      ->capture_default_str();
  cmd->add_option("--tower-probability", o.tower_probability,
                  "A box carries a tower of 4-6 boxes in all (per box)")
      ->capture_default_str();
  cmd->add_option("--touch-probability", o.touch_probability,
                  "A box stands beside an earlier column's base, touching it (per column)")
      ->capture_default_str();
  cmd->add_option("--aframe-probability", o.aframe_probability,
                  "Two boards lean on each other (per scene)")
      ->capture_default_str();
  cmd->add_option("--prop-probability", o.prop_probability,
                  "A board leans against a box's side face (per scene)")
      ->capture_default_str();
  cmd->add_flag("--hidden-under-stack", o.hidden_under_stack,
                "The removed supporter may carry a stack (hidden without hovering)");
  cmd->add_option("--min-objects", o.min_objects, "Fewest observed objects a scene (0: any)")
      ->capture_default_str();
  cmd->add_option("--max-objects", o.max_objects, "Most observed objects a scene (0: any)")
      ->capture_default_str();
  cmd->add_option("--stack3-probability", o.stack3_probability,
                  "A stacked box carries a third (per stack)")
      ->capture_default_str();
  cmd->add_option("--image-width", o.image_width, "Camera image width, pixels")
      ->capture_default_str();
  cmd->add_option("--image-height", o.image_height, "Camera image height, pixels")
      ->capture_default_str();
  cmd->add_option("--focal-px", o.focal_px, "Camera focal length, pixels")->capture_default_str();
  cmd->add_option("--sensor", flags->sensor,
                  "mono (one camera), stereo (a second camera at +baseline along x) or rgbd "
                  "(a depth for every keypoint); stereo and rgbd write version-2 scenes")
      ->capture_default_str();
  cmd->add_option("--baseline", o.baseline_m, "Stereo baseline, metres")->capture_default_str();
  cmd->add_option("--depth-sigma", flags->depth_sigma,
                  "RGB-D depth noise C0,C2: sigma = C0 + C2 z^2 metres [0.0005,0.0014]");
  cmd->callback([&run, flags] { run = [flags] { return run_synth(*flags); }; });
}

}  // namespace ksmc::cli
