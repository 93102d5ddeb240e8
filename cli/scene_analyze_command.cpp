// `ksmc scene analyze SCENE.json -r RULES.mln`: knowledge-supervised DDMCMC over the poses, then
// the scene graph with the query marginals (paper, "Data Driven MCMC" and result figures).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>

#include "cli/commands.hpp"
#include "cli/evidence_flags.hpp"
#include "cli/scene_draw.hpp"
#include "engine/infer/inference.hpp"
#include "scene/analysis/analyze.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/io.hpp"
#include "scene/render/graph_render.hpp"
#include "scene/render/report.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kAnalyzeCommand = "ksmc scene analyze";

struct AnalyzeFlags {
  std::string scene_path;
  std::string rules_path;
  scene::AnalyzeOptions options;
  AnalysisChoices choices;
  std::uint32_t samples = 0;  // 0 = the method's default
  std::string report_path, graph_path, overlay_path;
  double max_seconds = 0;
  WarningFlags warnings;
};

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  return ext.empty() ? ext : ext.substr(1);
}

/// Checks flag values that CLI11 cannot; returns an error message or empty.
std::string check_flags(AnalyzeFlags& f) {
  if (auto e = apply_analysis_choices(f.choices, f.samples, f.options); !e.empty()) return e;
  f.options.marginals.mcsat.sampler.seed = f.options.ddmcmc.seed;
  f.options.marginals.gibbs.sampler.seed = f.options.ddmcmc.seed;
  f.options.marginals.mcsat.sampler.cancel = interrupt_flag();
  f.options.marginals.gibbs.sampler.cancel = interrupt_flag();
  if (!f.graph_path.empty()) {
    const std::string ext = extension(f.graph_path);
    if (ext != "dot" && ext != "svg" && ext != "png")
      return "--graph " + f.graph_path + ": the file must end in .dot, .svg or .png";
  }
  if (!f.overlay_path.empty() && extension(f.overlay_path) != "png")
    return "--overlay " + f.overlay_path + ": the file must end in .png";
  // Load the picture module before the analysis, so that a missing one fails before any output.
  if (!f.overlay_path.empty() || (!f.graph_path.empty() && extension(f.graph_path) != "dot")) {
    try {
      (void)load_draw_module();
    } catch (const scene::RenderError& e) {
      return e.what();
    }
  }
  if (auto e = f.options.validate(); !e.empty()) return "invalid option: " + e;
  return {};
}

std::string chain_summary(const scene::Scene& sc, const scene::SceneAnalysis& a,
                          const scene::AnalyzeOptions& o) {
  const auto& c = a.chain;
  std::string out = fmt::format(
      "ddmcmc: {} iterations ({} moves), {} candidates, seed {}: accepted {} ({:.1f}%)\n",
      c.steps.size(), o.ddmcmc.moves == scene::MoveMode::PerObject ? "per-object" : "joint",
      o.ddmcmc.candidates, o.ddmcmc.seed, c.accepted, 100.0 * c.acceptance_rate());
  auto value = [](double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "-inf"; };
  out += fmt::format("  log likelihood {} -> {}, log prior {} -> {}",
                     value(c.initial.log_likelihood), value(c.best.log_likelihood),
                     value(c.initial.log_prior), value(c.best.log_prior));
  out += c.best_iteration < 0 ? std::string(" (the measured poses are best)\n")
                              : fmt::format(" (best at iteration {})\n", c.best_iteration);
  if (c.converged)
    out += fmt::format(
        "  converged: stopped after {} of {} iterations, the best state unchanged "
        "for {} sweeps\n",
        c.steps.size(), c.planned_iterations, o.ddmcmc.stall_sweeps);
  if (c.polish_moves > 0)
    out += fmt::format("  polish: {} object moves raised the best state's posterior\n",
                       c.polish_moves);
  if (o.likelihood.model == scene::LikelihoodModel::Robust)
    out += fmt::format("  likelihood robust (Gaussian-uniform mixture, outlier fraction {:g})\n",
                       o.likelihood.outlier_fraction);
  if (o.likelihood.pose_prior_scope == scene::PosePriorScope::All)
    out += fmt::format(
        "  pose prior on every object: the estimate as an observation ({:.1f} deg, {:.1f} mm)\n",
        o.likelihood.pose_prior_rot_rad * 180 / std::numbers::pi,
        o.likelihood.pose_prior_trans_m * 1000);
  std::vector<std::string> unobserved;
  for (const auto& obj : sc.objects)
    if (obj.keypoints.num_observations() == 0) unobserved.push_back(obj.id);
  if (!unobserved.empty())
    out += fmt::format("  no observations of {}: scored by the pose prior around the estimate{}\n",
                       fmt::join(unobserved, " "),
                       std::any_of(sc.objects.begin(), sc.objects.end(),
                                   [](const auto& obj) { return !obj.hypotheses.empty(); })
                           ? " and its hypotheses"
                           : "");
  std::size_t jumps = 0, jumps_accepted = 0;
  for (const auto& s : c.steps)
    if (s.hypothesis_jump) ++jumps, jumps_accepted += s.accepted ? 1 : 0;
  if (jumps > 0)
    out += fmt::format("  jumps to hypotheses: {} proposed, {} accepted\n", jumps, jumps_accepted);
  if (!c.initial.violation.empty())
    out += "  the measured poses break a hard rule: " + c.initial.violation + "\n";
  if (auto changes = scene::evidence_changes(sc, c.initial.evidence, c.best.evidence);
      !changes.empty())
    out +=
        fmt::format("  scene graph of the measured poses changed: {}\n", fmt::join(changes, " "));
  if (a.prior_stats.eliminations > 0)
    out += fmt::format(
        "  prior: {} scene graphs had a component above the enumeration bound and were summed "
        "by variable elimination (exact)\n",
        a.prior_stats.eliminations);
  if (a.prior_stats.approximations > 0)
    out += fmt::format(
        "  prior APPROXIMATED for {} scene graphs (largest approximated component {} atoms, "
        "beyond variable elimination; {}, largest standard error {:.3f})\n",
        a.prior_stats.approximations, a.prior_stats.largest_approximated_atoms,
        o.prior.mode == scene::PriorMode::Max ? "annealed search, a lower bound"
                                              : "annealed importance sampling",
        a.prior_stats.max_approx_std_error);
  out += "marginals: " + a.marginals.method;
  if (a.marginals.samples > 0) out += fmt::format(", {} samples", a.marginals.samples);
  if (!a.marginals.converged) out += ", NOT converged";
  out += "\n";
  if (!a.marginals.message.empty()) out += "  note: " + a.marginals.message + "\n";
  return out;
}

int write_outputs(const AnalyzeFlags& f, const scene::Scene& sc, const scene::SceneAnalysis& a) {
  if (!f.report_path.empty()) {
    auto err = write_file_atomically(f.report_path,
                                     scene::analysis_report_json(sc, a, f.options, f.rules_path));
    if (!err.empty()) {
      print_error(kAnalyzeCommand, err);
      return kBadInput;
    }
  }
  try {
    if (!f.graph_path.empty()) {
      const std::string dot = scene::scene_graph_dot(a.graph);
      const std::string ext = extension(f.graph_path);
      if (ext == "dot") {
        auto err = write_file_atomically(f.graph_path, dot);
        if (!err.empty()) throw scene::RenderError(err);
      } else {
        load_draw_module().render_dot(dot, f.graph_path, ext);
      }
    }
    if (!f.overlay_path.empty())
      load_draw_module().write_overlay(sc, a.chain.best.poses, a.graph, f.overlay_path);
  } catch (const scene::RenderError& e) {
    print_error(kAnalyzeCommand, e.what());
    return kBadInput;
  }
  return kOk;
}

int run_analyze(AnalyzeFlags& f) {
  const TimeBound bound(f.max_seconds);
  f.options.ddmcmc.cancel = interrupt_flag();
  f.options.ddmcmc.deadline = bound.deadline();
  if (auto e = check_flags(f); !e.empty()) {
    print_error(kAnalyzeCommand, e);
    return kBadInput;
  }
  scene::Scene sc;
  if (std::string bad = unreadable_file(f.scene_path); !bad.empty()) {
    print_error(kAnalyzeCommand, bad);
    return kBadInput;
  }
  try {
    sc = scene::load_scene(f.scene_path);
  } catch (const scene::SceneError& e) {
    print_file_error(kAnalyzeCommand, f.scene_path, e.what());
    return kBadInput;
  }
  for (const std::string& w : sc.warnings) print_warning(kAnalyzeCommand, f.scene_path + ": " + w);
  grammar::SourceManager sources;
  grammar::Diagnostics diags(f.warnings.options());
  auto model = scene::load_scene_rules(f.rules_path, sc, sources, diags);
  print_diagnostics(diags, sources, kAnalyzeCommand);
  if (!model || diags.has_errors()) return kBadInput;

  scene::SceneAnalysis a;
  try {
    a = scene::analyze_scene(sc, *model, f.options);
  } catch (const std::invalid_argument& e) {
    std::cerr << f.scene_path << ": error: " << e.what() << "\n";
    return kBadInput;
  } catch (const scene::PriorError& e) {
    print_error(kAnalyzeCommand, e.what());
    return kBadInput;
  } catch (const engine::InferenceError& e) {
    if (interrupt_flag()->load()) return report_interrupted(kAnalyzeCommand, "the DDMCMC chain");
    print_error(kAnalyzeCommand, std::string("inference failed: ") + e.what());
    return kBadInput;
  }
  if (a.chain.cancelled || interrupt_flag()->load()) {
    return report_interrupted(kAnalyzeCommand,
                              fmt::format("{} of {} DDMCMC iterations", a.chain.steps.size(),
                                          a.chain.planned_iterations));
  }
  if (a.chain.stopped_early) {
    print_note(kAnalyzeCommand,
               fmt::format("time bound of {} s (--max-seconds) reached after {} of {} DDMCMC "
                           "iterations; the answer is the best state of those",
                           f.max_seconds, a.chain.steps.size(), a.chain.planned_iterations));
  }
  std::cout << fmt::format("scene {} ({} objects), rules {}\n", f.scene_path, sc.objects.size(),
                           f.rules_path)
            << chain_summary(sc, a, f.options) << scene::format_scene_graph(a.graph) << std::flush;
  return write_outputs(f, sc, a);
}

}  // namespace

void add_scene_analyze_command(CLI::App& scene, Runner& run) {
  auto flags = std::make_shared<AnalyzeFlags>();
  auto* cmd = scene.add_subcommand(
      "analyze",
      "DDMCMC over the object poses with the rules as prior; scene graph and the "
      "false/hidden marginals");
  auto& o = flags->options;
  cmd->add_option("scene", flags->scene_path, "Scene file (*.scene.json)")->required();
  cmd->add_option("-r,--rules", flags->rules_path, "Rules file (.mln), e.g. rules/tabletop.mln")
      ->required();
  cmd->add_option("--iterations", o.ddmcmc.iterations, "MH iterations (one move each)")
      ->capture_default_str();
  cmd->add_option("--candidates", o.ddmcmc.candidates, "Gaussian candidates per iteration")
      ->capture_default_str();
  cmd->add_option("--seed", o.ddmcmc.seed, "Seed of the chain and of the samplers")
      ->capture_default_str();
  cmd->add_option("--moves", flags->choices.moves, "object (one object per iteration) or joint")
      ->capture_default_str();
  cmd->add_flag("--no-pnp", flags->choices.no_pnp,
                "Gaussian noise candidates only (no PnP fit, Laplace or snap candidates)");
  cmd->add_option("--method", flags->choices.method,
                  "Final marginals: auto (exact when small, else mcsat), exact, mcsat, gibbs")
      ->capture_default_str();
  cmd->add_option("--prior", flags->choices.prior,
                  "Prior of a scene graph: mean (log sum over the completions of the query atoms "
                  "minus log of their number under the hard rules), sum (log sum over the "
                  "completions) or max (score of its most probable world); "
                  "docs/scene-analysis.md")
      ->capture_default_str();
  cmd->add_option("--samples", flags->samples, "Samples for mcsat/gibbs (default 20000)");
  cmd->add_option("--likelihood", flags->choices.likelihood,
                  "gaussian (the paper's sensor model) or robust (Gaussian-uniform mixture per "
                  "observation, for outlier matches)")
      ->capture_default_str();
  cmd->add_option("--outlier-fraction", o.likelihood.outlier_fraction,
                  "Robust likelihood: prior probability that an observation is an outlier")
      ->capture_default_str();
  cmd->add_option("--report", flags->report_path, "Write a JSON report of the run");
  cmd->add_option("--graph", flags->graph_path, "Write the scene graph (.dot, .svg or .png)");
  cmd->add_option("--overlay", flags->overlay_path, "Draw the boxes into the camera view (.png)");
  add_max_seconds_option(*cmd, flags->max_seconds,
                         "the chain stops at it with the best state so far, and the final "
                         "marginals' samplers get what is left");
  add_analysis_flags(*cmd, o);
  add_evidence_flags(*cmd, o.prior.evidence);
  add_warning_flags(*cmd, flags->warnings);
  cmd->callback([&run, flags] { run = [flags] { return run_analyze(*flags); }; });
}

}  // namespace ksmc::cli
