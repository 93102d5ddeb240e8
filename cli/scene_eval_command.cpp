// `ksmc scene eval DIR -r RULES.mln [--repeats R] [--format json] [--sweep KEY=v1,v2,...]`: runs
// the scene analysis on every labelled scene of a folder and scores it (scene/datasets/eval.hpp); a
// sweep regenerates `scene synth` scenes from their provenance at each noise level and plots the
// scores.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/evidence_flags.hpp"
#include "cli/scene_draw.hpp"
#include "scene/analysis/prior.hpp"
#include "scene/datasets/eval.hpp"
#include "scene/datasets/eval_report.hpp"
#include "scene/datasets/synth.hpp"
#include "scene/model/io.hpp"
#include "scene/render/graph_render.hpp"
#include "scene/render/plot.hpp"

namespace ksmc::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kEvalCommand = "ksmc scene eval";

struct EvalFlags {
  std::string dir, rules_path, format = "text", output_path, sweep, plot_path, poses = "best";
  AnalysisChoices choices;
  std::uint64_t samples = 0;
  scene::EvalOptions options;
  WarningFlags warnings;
};

struct LoadedScene {
  std::string name;  // file name
  scene::Scene scene;
};

struct Sweep {
  std::string key;
  std::vector<double> levels;
};

int fail(const std::string& message) {
  print_error(kEvalCommand, message);
  return kBadInput;
}

/// An error about one file: `FILE: error: ...`.
int fail_file(const std::string& path, const std::string& message) {
  print_file_error(kEvalCommand, path, path + ": " + message);
  return kBadInput;
}

/// The folder an output file goes to must exist (checked before the runs).
std::string check_output_path(const std::string& path, const char* flag) {
  if (path.empty()) return {};
  std::error_code ec;
  const fs::path parent = fs::absolute(fs::path(path), ec).parent_path();
  if (!fs::is_directory(parent, ec))
    return std::string(flag) + " " + path + ": folder " + parent.string() + " does not exist";
  return {};
}

/// KEY=v1,v2,... with KEY pose-noise (degrees and millimetres alike), keypoint-noise (pixels) or
/// outliers (fraction); error message or empty.
std::string parse_sweep(const std::string& text, Sweep& sweep) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    return "--sweep: expected KEY=v1,v2,... (KEY pose-noise, keypoint-noise or outliers), got '" +
           text + "'";
  sweep.key = text.substr(0, eq);
  if (sweep.key != "pose-noise" && sweep.key != "keypoint-noise" && sweep.key != "outliers")
    return "--sweep: unknown key '" + sweep.key +
           "' (expected pose-noise, keypoint-noise or outliers)";
  std::string rest = text.substr(eq + 1);
  std::size_t start = 0;
  while (start <= rest.size()) {
    const std::size_t end = std::min(rest.find(',', start), rest.size());
    const std::string item = rest.substr(start, end - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (used != item.size() || item.empty() || !std::isfinite(v))
      return "--sweep: '" + item + "' is not a number";
    if (!sweep.levels.empty() && v <= sweep.levels.back()) return "--sweep: levels must increase";
    sweep.levels.push_back(v);
    start = end + 1;
  }
  return {};
}

void set_level(scene::SynthOptions& o, const std::string& key, double v) {
  if (key == "pose-noise") o.pose_noise_deg = o.pose_noise_mm = v;
  if (key == "keypoint-noise") o.keypoint_noise_px = v;
  if (key == "outliers") o.outlier_fraction = v;
}

/// Every DIR/*.scene.json, sorted by name. Prints the error and returns false on a bad folder or
/// scene.
bool load_scenes(const std::string& dir, std::vector<LoadedScene>& out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fail(dir + ": not a folder"), false;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 11 && name.ends_with(".scene.json"))
      files.push_back(e.path());
  }
  if (ec) return fail(dir + ": " + ec.message()), false;
  std::sort(files.begin(), files.end());
  if (files.empty()) return fail(dir + ": no *.scene.json files"), false;
  for (const auto& f : files) {
    LoadedScene s;
    s.name = f.filename().string();
    try {
      s.scene = scene::load_scene(f.string());
    } catch (const scene::SceneError& e) {
      print_file_error(kEvalCommand, f.string(), e.what());
      return false;
    }
    if (!s.scene.ground_truth)
      return fail_file(f.string(), "ground_truth: missing (nothing to score)"), false;
    try {
      (void)scene::scene_truth(s.scene);
    } catch (const std::invalid_argument& e) {
      return fail_file(f.string(), e.what()), false;
    }
    out.push_back(std::move(s));
  }
  return true;
}

/// Evaluates every scene; returns kOk, or the exit code after printing a rules or option error
/// or an interruption.
int evaluate_all(const EvalFlags& f, const std::vector<LoadedScene>& scenes,
                 std::vector<scene::SceneEval>& out) {
  for (const LoadedScene& s : scenes) {
    grammar::SourceManager sources;
    grammar::Diagnostics diags(f.warnings.options());
    auto model = scene::load_scene_rules(f.rules_path, s.scene, sources, diags);
    print_diagnostics(diags, sources, kEvalCommand);
    if (!model || diags.has_errors()) return kBadInput;
    try {
      out.push_back(scene::evaluate_scene(s.name, s.scene, *model, f.options));
    } catch (const std::invalid_argument& e) {
      return fail(s.name + ": " + e.what());
    }
    if (interrupt_flag()->load())
      return report_interrupted(
          kEvalCommand, fmt::format("evaluating scene {} of {}", out.size(), scenes.size()));
  }
  return kOk;
}

int emit(const EvalFlags& f, const std::string& text) {
  if (f.output_path.empty()) {
    std::cout << text << std::flush;
    return kOk;
  }
  if (auto err = write_file_atomically(f.output_path, text); !err.empty()) return fail(err);
  return kOk;
}

int run_sweep(const EvalFlags& f, const Sweep& sweep, const std::vector<LoadedScene>& scenes) {
  std::vector<scene::SynthOrigin> origins;
  for (const LoadedScene& s : scenes) {
    try {
      origins.push_back(scene::synth_origin(s.scene.provenance_json));
    } catch (const scene::SynthError& e) {
      return fail(s.name +
                  ": --sweep regenerates scenes written by `ksmc scene synth`: " + e.what());
    }
    scene::SynthOptions o = origins.back().options;
    for (double v : sweep.levels) {
      set_level(o, sweep.key, v);
      if (auto e = o.validate(); !e.empty())
        return fail(fmt::format("--sweep {}={:g}: {}", sweep.key, v, e));
    }
  }
  std::vector<scene::SweepPoint> points;
  for (double v : sweep.levels) {
    std::vector<LoadedScene> level;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      scene::SynthOptions o = origins[i].options;
      set_level(o, sweep.key, v);
      try {
        level.push_back(
            {scenes[i].name, scene::synth_scene(o, origins[i].seed, origins[i].index).scene});
      } catch (const scene::SynthError& e) {
        return fail(scenes[i].name + ": " + e.what());
      }
    }
    scene::SweepPoint p;
    p.level = v;
    if (int code = evaluate_all(f, level, p.scenes); code != kOk) return code;
    p.summary = scene::summarize(p.scenes);
    points.push_back(std::move(p));
  }
  scene::LinePlot plot;
  const char* unit = sweep.key == "pose-noise"       ? " (deg and mm, std. dev. per axis)"
                     : sweep.key == "keypoint-noise" ? " (px, std. dev. per axis)"
                                                     : " (fraction of keypoints)";
  plot.title = fmt::format("ksmc scene eval: {} scenes, {} repeat(s), {}", scenes.size(),
                           f.options.repeats, fs::path(f.rules_path).filename().string());
  plot.x_label = sweep.key + unit;
  plot.y_label = "fraction";
  plot.x = sweep.levels;
  auto series = [&](const char* name, auto get) {
    scene::PlotSeries s{name, {}};
    for (const auto& p : points) s.y.push_back(get(p.summary));
    plot.series.push_back(std::move(s));
  };
  using S = scene::EvalSummary;
  series("hidden recall", [](const S& s) { return s.hidden.recall(); });
  series("hidden precision", [](const S& s) { return s.hidden.precision(); });
  series("false recall", [](const S& s) { return s.false_estimate.recall(); });
  series("false precision", [](const S& s) { return s.false_estimate.precision(); });
  series("support edges ok", [](const S& s) {
    return s.support_truth == 0 ? NAN
                                : 1.0 - static_cast<double>(s.support_missing + s.support_extra) /
                                            static_cast<double>(s.support_truth);
  });
  series("stable scenes", [](const S& s) { return s.stability(); });
  series("correct scenes", [](const S& s) {
    return s.scenes == 0 ? NAN : static_cast<double>(s.correct_scenes) / s.scenes;
  });
  const auto png = load_draw_module().plot_png(plot);  // loaded by run_eval already
  if (auto err = write_file_atomically(f.plot_path, std::string(png.begin(), png.end()));
      !err.empty())
    return fail(err);
  return emit(f, f.format == "json" ? scene::sweep_json(sweep.key, points, f.options)
                                    : scene::format_sweep_table(sweep.key, points));
}

int run_eval(EvalFlags& f) {
  if (f.format != "text" && f.format != "json")
    return fail("--format: expected text or json, got '" + f.format + "'");
  Sweep sweep;
  if (!f.sweep.empty()) {
    if (auto e = parse_sweep(f.sweep, sweep); !e.empty()) return fail(e);
    if (f.plot_path.empty()) return fail("--sweep needs --plot FILE.png");
  }
  if (!f.plot_path.empty() && fs::path(f.plot_path).extension() != ".png")
    return fail("--plot " + f.plot_path + ": the file must end in .png");
  if (!f.plot_path.empty() && f.sweep.empty()) return fail("--plot needs --sweep");
  if (f.poses == "best")
    f.options.poses = scene::EvalPoses::Best;
  else if (f.poses == "measured")
    f.options.poses = scene::EvalPoses::Measured;
  else if (f.poses == "true")
    f.options.poses = scene::EvalPoses::True;
  else
    return fail("--poses: expected best, measured or true, got '" + f.poses + "'");
  if (auto e = apply_analysis_choices(f.choices, f.samples, f.options.analyze); !e.empty())
    return fail(e);
  if (auto e = f.options.validate(); !e.empty()) return fail("invalid option: " + e);
  if (auto e = check_output_path(f.output_path, "-o"); !e.empty()) return fail(e);
  if (auto e = check_output_path(f.plot_path, "--plot"); !e.empty()) return fail(e);
  if (!f.plot_path.empty()) {
    // The picture module is loaded before the sweep, so that a missing one fails before it.
    try {
      (void)load_draw_module();
    } catch (const scene::RenderError& e) {
      return fail(e.what());
    }
  }
  auto& a = f.options.analyze;
  a.ddmcmc.cancel = a.marginals.mcsat.sampler.cancel = a.marginals.gibbs.sampler.cancel =
      interrupt_flag();
  std::vector<LoadedScene> scenes;
  if (!load_scenes(f.dir, scenes)) return kBadInput;
  if (!f.sweep.empty()) return run_sweep(f, sweep, scenes);
  std::vector<scene::SceneEval> results;
  if (int code = evaluate_all(f, scenes, results); code != kOk) return code;
  const scene::EvalSummary summary = scene::summarize(results);
  if (f.format == "json") return emit(f, scene::eval_json(results, summary, f.options));
  std::string text = fmt::format("decisions at the {} poses; rules {}\n",
                                 scene::eval_poses_name(f.options.poses), f.rules_path) +
                     scene::format_eval_table(summary);
  const std::string mistakes = scene::format_eval_mistakes(results);
  text += mistakes.empty() ? "no mistakes\n" : "mistakes:\n" + mistakes;
  return emit(f, text);
}

}  // namespace

void add_scene_eval_command(CLI::App& scene_app, Runner& run) {
  auto flags = std::make_shared<EvalFlags>();
  auto* cmd = scene_app.add_subcommand(
      "eval",
      "Run the analysis on every labelled scene of a folder and score it against the ground "
      "truth (precision, recall, undecided, support edges, stability across repeats)");
  auto& o = flags->options;
  cmd->add_option("dir", flags->dir, "Folder of *.scene.json files with ground_truth")->required();
  cmd->add_option("-r,--rules", flags->rules_path, "Rules file (.mln), e.g. rules/tabletop.mln")
      ->required();
  cmd->add_option("--repeats", o.repeats, "Runs per scene, with seeds seed, seed+1, ...")
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the first repeat")->capture_default_str();
  cmd->add_option("--iterations", o.analyze.ddmcmc.iterations, "MH iterations per run")
      ->capture_default_str();
  cmd->add_option("--candidates", o.analyze.ddmcmc.candidates, "Candidates per iteration")
      ->capture_default_str();
  cmd->add_flag("--no-pnp", flags->choices.no_pnp, "Gaussian noise candidates only");
  cmd->add_option("--moves", flags->choices.moves, "object or joint, as in scene analyze")
      ->capture_default_str();
  cmd->add_option("--method", flags->choices.method,
                  "Final marginals: auto, exact, mcsat or gibbs, as in scene analyze")
      ->capture_default_str();
  cmd->add_option("--samples", flags->samples, "Samples for mcsat/gibbs (default 20000)");
  add_max_seconds_option(*cmd, o.max_seconds_per_run,
                         "of each run's analysis (as scene analyze's for one scene): the chain "
                         "stops at it with the best state so far");
  cmd->add_option("--prior", flags->choices.prior,
                  "Prior of a scene graph, as in scene analyze: mean, sum or max")
      ->capture_default_str();
  cmd->add_option("--likelihood", flags->choices.likelihood,
                  "gaussian or robust, as in scene analyze")
      ->capture_default_str();
  cmd->add_option("--outlier-fraction", o.analyze.likelihood.outlier_fraction,
                  "Robust likelihood: prior probability that an observation is an outlier")
      ->capture_default_str();
  cmd->add_option("--format", flags->format, "text or json")->capture_default_str();
  cmd->add_option("-o,--output", flags->output_path, "Write the table or JSON here (atomically)");
  cmd->add_option("--sweep", flags->sweep,
                  "KEY=v1,v2,...: regenerate the scenes (from their scene synth provenance) at "
                  "each level and evaluate; KEY pose-noise (deg and mm), keypoint-noise (px), "
                  "outliers (fraction)");
  cmd->add_option("--poses", flags->poses,
                  "Decide at the analysis' best state (best), at the measured poses (measured) "
                  "or at the true poses of synth scenes (true): which errors the chain adds")
      ->capture_default_str();
  cmd->add_option("--plot", flags->plot_path, "With --sweep: the plot of the scores (.png)");
  add_analysis_flags(*cmd, o.analyze);
  add_evidence_flags(*cmd, o.analyze.prior.evidence);
  add_warning_flags(*cmd, flags->warnings);
  cmd->callback([&run, flags] { run = [flags] { return run_eval(*flags); }; });
}

}  // namespace ksmc::cli
