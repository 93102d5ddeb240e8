// `ksmc infer MODEL.mln -e EVIDENCE.db -q QUERY [--method exact|mcsat|gibbs|map] ...`: marginals
// of the query atoms (Alchemy's `atom probability` lines by default) or a MAP state.
//
// Exit codes: 0 success; 2 bad input or usage (also inference that cannot run: a component too
// large for --method exact, hard formulas that cannot be satisfied); 130 interrupted (Ctrl-C or
// SIGTERM). Interrupted while grounding or before the first sample: nothing is written. While
// sampling: the marginals so far are written (marked not converged) and the exit code is still
// 130; a second signal ends the process at once (cli/common.cpp).
// --max-seconds bounds the whole run: grounding past it is an error (exit 2, nothing written);
// the samplers get what is left and stop early with a note. --sample-seconds (default 60) bounds
// the automatic sample count; the samplers stop there and the verdict says whether they converged.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/commands.hpp"
#include "cli/ground_setup.hpp"
#include "cli/grounding_flags.hpp"
#include "cli/infer_output.hpp"
#include "cli/load.hpp"
#include "engine/ground/grounder.hpp"
#include "engine/infer/inference.hpp"
#include "engine/learn/probability_fit.hpp"
#include "fmt/format.h"
#include "grammar/parse.hpp"

namespace ksmc::cli {
namespace {

/// Gives the heap pages freed so far back to the system (glibc keeps them otherwise); a
/// no-op elsewhere.
void release_free_heap() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

constexpr const char* kInferCommand = "ksmc infer";

struct InferArgs {
  GroundingFlags in;
  std::string method = "mcsat";
  engine::SamplerOptions sampler = [] {
    engine::SamplerOptions o;
    o.chains = 4;   // several chains: R-hat shows chains stuck in different modes
    o.threads = 0;  // one per chain, up to the cores (the output does not depend on it)
    return o;
  }();
  /// Sampling time bound in seconds (0 = none); the default applies to the automatic sample
  /// count only, an explicit value to every run.
  double sample_seconds = 60;
  bool sample_seconds_given = false;
  engine::ExactOptions exact;
  engine::MaxWalkSatOptions map;
  bool map_exact = false;  ///< --method map --exact: integer programming instead of MaxWalkSAT
  std::string format = "text";
  int precision = 6;
  std::string output;
  WarningFlags warnings;
};

/// A marginal that is not a probability (NaN, infinite, outside [0, 1] beyond rounding) is a
/// bug; it is never printed. Returns the first such atom's message, or empty.
std::string bad_marginal(const std::vector<ReportedAtom>& atoms, const std::vector<double>& p) {
  for (const ReportedAtom& a : atoms) {
    const double v = a.atom < p.size() ? p[a.atom] : std::nan("");
    if (!(v >= -1e-9 && v <= 1 + 1e-9)) {
      return fmt::format(
          "internal error: the computed marginal of {} is {}, not a probability; nothing "
          "written (please report this with the input files)",
          a.name, v);
    }
  }
  return {};
}

// Progress on stderr, only on a terminal; calls come serialized from the sampler. Shows what is
// known (samples, time, the current worst standard error and R-hat), not a percentage.
class Progress {
 public:
  explicit Progress(bool on) : on_(on) {}
  std::function<void(const engine::SamplerProgress&)> callback() {
    if (!on_) return {};
    return [this](const engine::SamplerProgress& p) {
      std::string line = fmt::format("ksmc infer: {} samples, {:.1f} s", p.samples, p.seconds);
      if (!std::isnan(p.max_std_error)) {
        line += fmt::format(", worst std error {:.4f}", p.max_std_error);
      }
      if (!std::isnan(p.rhat)) line += fmt::format(", R-hat {:.3f}", p.rhat);
      const std::size_t width = std::max(width_, line.size());
      std::cerr << "\r" << line << std::string(width - line.size(), ' ') << std::flush;
      width_ = width;
    };
  }
  void clear() {
    if (width_ > 0) std::cerr << "\r" << std::string(width_, ' ') << "\r" << std::flush;
    width_ = 0;
  }

 private:
  bool on_;
  std::size_t width_ = 0;
};

// A hard conflict found by unit propagation, at the formula it comes from, with the ground clause
// (its unknown atoms; evidence is already folded in) or the mutex block left without a true atom.
void report_hard_conflict(const engine::HardConflictError& e, const engine::Model& model,
                          const engine::GroundNetwork& net, grammar::Diagnostics& diags) {
  const auto name = [&](engine::AtomId a) { return engine::atom_name(model, net, a); };
  if (e.clause == engine::HardConflictError::kNone) {
    std::string atoms;
    for (engine::AtomId a : net.block_atoms(e.block))
      atoms += (atoms.empty() ? "" : ", ") + name(a);
    diags.error({},
                "no state satisfies the hard formulas with this evidence: unit propagation "
                "over the hard clauses leaves no atom of the mutex block {" +
                    atoms + "} that may be true (or forces two)");
    return;
  }
  const auto clause_text = [&](std::uint32_t c) {
    std::string text;
    for (engine::Literal l : net.clause(c)) {
      text += (text.empty() ? "" : " v ") + std::string(l.negated() ? "!" : "") + name(l.atom());
    }
    return text;
  };
  const std::string clause = clause_text(e.clause);
  const std::uint32_t src = net.feature(e.feature).source;
  const bool known = src < model.formulas.size();
  grammar::Diagnostic& d = diags.error(
      known ? model.formulas[src].loc : grammar::SourceLoc{},
      "no state satisfies the hard formulas with this evidence: unit propagation over the "
      "hard clauses (from the evidence) forces every literal of this ground clause of " +
          (known ? "hard formula '" + model.formulas[src].text + "'"
                 : std::string("a hard formula")) +
          " false: " + clause);
  for (const auto& [atom, why] : e.forced_by) {
    const auto a = engine::make_id<engine::AtomId>(atom);
    if (why == engine::HardConflictError::kNone) continue;
    const std::uint32_t f = net.feature(net.clause_feature(why)).source;
    if (f >= model.formulas.size()) continue;
    bool value = true;
    for (engine::Literal l : net.clause(why)) {
      if (l.atom() == a) value = !l.negated();
    }
    d.notes.push_back(
        {model.formulas[f].loc,
         fmt::format("{} is forced {} by hard formula '{}' (ground clause with the "
                     "evidence folded in: {})",
                     name(a), value ? "true" : "false", model.formulas[f].text, clause_text(why))});
  }
}

// Chains that disagree (R-hat at or above the criterion) or barely move (ESS far below it) are
// stuck: the warning says what to try for the method in use.
void warn_if_stuck(const engine::InferenceResult& r, const std::string& method) {
  if (r.diagnostics.empty()) return;
  std::size_t disagree = 0, slow = 0;
  for (const engine::AtomDiagnostics& d : r.diagnostics) {
    if (!std::isnan(d.rhat) && d.rhat >= r.criterion_rhat) ++disagree;
    if (d.ess < r.criterion_ess / 4) ++slow;
  }
  if (disagree == 0 && slow == 0) return;
  const std::string advice =
      method == "gibbs"
          ? "single-site Gibbs cannot cross states that hard formulas cut apart: try --method "
            "mcsat"
          : "MC-SAT mixes slowly here (near-deterministic or symmetric couplings): give it more "
            "time (--sample-seconds) or samples, and compare two --seed values";
  if (disagree > 0) {
    std::cerr << fmt::format(
        "{}: warning: the chains disagree on {} atom(s) (R-hat up to {:.3f} >= {:g}): the "
        "sampler is stuck and these marginals are unreliable; {}\n",
        kInferCommand, disagree, r.rhat, r.criterion_rhat, advice);
  } else {
    std::cerr << fmt::format(
        "{}: warning: {} atom(s) have an effective sample size below {:g} (smallest {:.1f}): "
        "the sampler barely moves and these marginals are unreliable; {}\n",
        kInferCommand, slow, r.criterion_ess / 4, r.min_ess, advice);
  }
}

int run_infer(const InferArgs& args) {
  const TimeBound bound(args.sampler.max_seconds);
  grammar::SourceManager sources;
  grammar::Diagnostics diags(args.warnings.options());
  const auto fail = [&] {
    print_diagnostics(diags, sources, kInferCommand);
    return kBadInput;
  };
  PreparedGrounding prepared = load_and_prepare(kInferCommand, args.in, bound, sources, diags);
  if (!prepared.setup) return prepared.exit_code;
  auto& setup = prepared.setup;
  if (args.map_exact && args.method != "map") {
    print_error(kInferCommand,
                "--exact needs --method map (for exact marginals use --method exact)");
    return kBadInput;
  }
  if (setup->query_items == 0) {
    print_error(kInferCommand, "no query: give -q PREDICATES/ATOMS or --query-file FILE");
    return kBadInput;
  }
  if (!setup->model.probability_constraints.empty()) {
    // ProbCog/pracmln `P(F) = p`: fit the constrained weights on the prior first.
    if (args.in.weight_split == "clauses") {
      print_error(kInferCommand,
                  "probability constraints with --weight-split clauses are not "
                  "supported yet");
      return kBadInput;
    }
    engine::ProbabilityFitOptions fit_options;
    fit_options.mcsat.sampler.seed = args.sampler.seed;
    auto fit = engine::fit_probability_constraints(setup->model, fit_options, diags);
    if (!fit) {
      print_diagnostics(diags, sources, kInferCommand);
      return kBadInput;
    }
    std::cerr << fmt::format(
        "{}: note: {} probability constraint{} fitted ({}, {} weight update{}, max |P - p| = "
        "{:.6f}{})\n",
        kInferCommand, setup->model.probability_constraints.size(),
        setup->model.probability_constraints.size() == 1 ? "" : "s",
        fit->sampled ? "MC-SAT" : "exact", fit->updates, fit->updates == 1 ? "" : "s",
        fit->max_deviation, fit->converged ? "" : ", not converged");
  }
  const engine::Model& model = setup->model;

  const auto t_ground = std::chrono::steady_clock::now();
  std::optional<engine::GroundNetwork> net;
  try {
    // The network is self-contained: the evidence atoms are freed as soon as the grounder's
    // tables hold them (issue 18).
    net = engine::ground(model, std::move(setup->world), setup->query, setup->options, diags);
  } catch (const engine::GroundingStopped& stop) {
    print_diagnostics(diags, sources, kInferCommand);
    return report_grounding_stopped(kInferCommand, stop, sources, args.sampler.max_seconds);
  }
  print_diagnostics(diags, sources, kInferCommand);
  if (!net || diags.has_errors()) return kBadInput;
  // Nothing after this is located in the evidence files (later messages point at formulas):
  // their text (a .db can be 7 MB, and its line index 1.3 MB) is freed before the samplers
  // start (issue 18).
  for (std::uint32_t f = 0; f < sources.size(); ++f) {
    if (std::find(args.in.evidence.begin(), args.in.evidence.end(), sources.name(f)) !=
        args.in.evidence.end()) {
      sources.release_text(f);
    }
  }
  // And the heap pages that reading and grounding freed go back to the system before the
  // sampler threads allocate theirs (glibc keeps them otherwise: 2-5 MB of the peak at 32,000
  // people of the synthetic smokers).
  release_free_heap();
  RunInfo info;
  info.atoms = net->num_atoms();
  info.features = net->num_features();
  info.clauses = net->num_clauses();
  info.components = net->num_components();
  info.ground_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ground).count();

  std::vector<ReportedAtom> reported;
  for (std::size_t a = 0; a < net->num_atoms(); ++a) {
    auto id = engine::make_id<engine::AtomId>(a);
    if (net->is_query(id)) {
      reported.push_back({engine::atom_name(model, *net, id), static_cast<std::uint32_t>(a)});
    }
  }
  std::sort(reported.begin(), reported.end(), [](const ReportedAtom& x, const ReportedAtom& y) {
    return natural_less(x.name, y.name);
  });
  if (reported.empty()) {
    print_note(kInferCommand,
               "the query matches no unknown atom (its atoms are all evidence, or a type of its "
               "arguments has no constants): nothing to report");
  }

  Progress progress(stderr_is_terminal());
  std::string text, verdict_line;
  const std::atomic<bool>* cancel = interrupt_flag();
  try {
    if (args.method == "map") {
      engine::MapResult r;
      if (args.map_exact) {
        engine::ExactMapOptions eo;
        eo.max_seconds = bound.remaining_seconds();
        eo.cancel = cancel;
        r = engine::infer_map_exact(*net, eo);
      } else {
        engine::MaxWalkSatOptions mo = args.map;
        mo.seed = args.sampler.seed;
        mo.max_seconds = bound.remaining_seconds();
        mo.cancel = cancel;
        r = engine::infer_map(*net, mo);
      }
      if (cancel->load()) {
        std::cerr << fmt::format(
            "ksmc infer: interrupted after {} MaxWalkSAT flips ({:.2f} s); "
            "nothing written\n",
            r.flips, r.seconds);
        return kInterrupted;
      }
      text = format_map(reported, r, args.format, info);
      if (args.map_exact) {
        verdict_line = fmt::format("cost {:.6g}", r.cost);
        if (!std::isnan(r.lp_bound)) {
          verdict_line +=
              fmt::format(", LP bound {:.6g}, gap {:.6g}", r.lp_bound, r.cost - r.lp_bound);
        }
        verdict_line += r.optimal ? " (optimal: the integer program was solved exactly)"
                                  : " (NOT proved optimal)";
      }
      if (r.stopped_early) print_note(kInferCommand, r.message);
    } else {
      engine::InferenceResult r;
      engine::SamplerOptions so = args.sampler;
      so.cancel = cancel;
      so.max_seconds = bound.remaining_seconds();
      if (args.sample_seconds > 0 && (so.samples == 0 || args.sample_seconds_given)) {
        so.max_seconds = so.max_seconds > 0 ? std::min(so.max_seconds, args.sample_seconds)
                                            : args.sample_seconds;
      }
      so.progress = progress.callback();
      if (args.method == "exact") {
        r = engine::infer_exact(*net, args.exact);
      } else if (args.method == "gibbs") {
        engine::GibbsOptions go;
        go.sampler = so;
        r = engine::infer_gibbs(*net, go);
      } else {
        engine::McSatOptions mo;
        mo.sampler = so;
        r = engine::infer_mcsat(*net, mo);
      }
      progress.clear();
      // The samplers' memory goes back before the output text is built (8 MB at 44,806
      // marginals, allocated apart from the heap the samplers freed: 66 -> 74 MB at 32,000
      // people of the synthetic smokers otherwise).
      release_free_heap();
      if (std::string bad = bad_marginal(reported, r.marginals); !bad.empty()) {
        print_error(kInferCommand, bad);
        return kBadInput;
      }
      text = format_marginals(reported, r, args.format, args.precision, info);
      if (cancel->load()) {
        // First signal: the marginals so far are written, marked not converged.
        r.converged = false;
        text = format_marginals(reported, r, args.format, args.precision, info);
        if (int code = write_output(kInferCommand, args.output, text); code != kOk) return code;
        std::cerr << fmt::format(
            "ksmc infer: interrupted after {} samples ({:.2f} s); the marginals so far are "
            "written, NOT converged\n",
            r.samples, r.seconds);
        print_note(kInferCommand, format_verdict(reported, r));
        return kInterrupted;
      }
      if (r.stopped_early || r.message.find("criteria") != std::string::npos) {
        print_note(kInferCommand, r.message);
      }
      warn_if_stuck(r, args.method);
      if (std::string verdict = format_verdict(reported, r); !verdict.empty()) {
        verdict_line = verdict;
      }
    }
  } catch (const engine::HardConflictError& e) {
    progress.clear();
    report_hard_conflict(e, model, *net, diags);
    return fail();
  } catch (const engine::InferenceError& e) {
    progress.clear();
    if (cancel->load()) {
      std::cerr << "ksmc infer: interrupted before the first sample; nothing written\n";
      return kInterrupted;
    }
    print_error(kInferCommand, e.what());
    return kBadInput;
  }
  if (cancel->load()) return report_interrupted(kInferCommand, "inference");
  const int code = write_output(kInferCommand, args.output, text);
  if (code == kOk && !verdict_line.empty()) print_note(kInferCommand, verdict_line);
  return code;
}

}  // namespace

void add_infer_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<InferArgs>();
  auto* cmd = app.add_subcommand(
      "infer", "Marginals of query atoms (MC-SAT by default) or a MAP state of a model");
  add_input_options(*cmd, args->in, "The .mln file (Alchemy: -i)");
  cmd->add_option("--method", args->method,
                  "exact (enumeration per component), mcsat (default), gibbs, or map "
                  "(MaxWalkSAT); Alchemy: -ms, -p, -m")
      ->check(CLI::IsMember({"exact", "mcsat", "gibbs", "map"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->sampler.seed, "Random seed (same seed and threads: same output)")
      ->capture_default_str();
  cmd->add_option("--samples", args->sampler.samples,
                  "Samples per chain after burn-in, exactly (Alchemy: -maxSteps); default: "
                  "automatic, at least --min-samples, then until every sampled query marginal "
                  "meets --max-rhat, --min-ess and --target-error, or --sample-seconds")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--target-error", args->sampler.target_error,
                  "Convergence criterion and automatic stop: standard error of every sampled "
                  "query marginal at most this (0.005: 0.02 is 4 standard errors)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--min-samples", args->sampler.min_samples,
                  "Automatic stop: samples per chain at least")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-samples", args->sampler.max_samples,
                  "Automatic stop: samples per chain at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--burn-in", args->sampler.burn_in, "Samples per chain discarded first")
      ->capture_default_str();
  cmd->add_option("--chains", args->sampler.chains,
                  "Independent chains from random starts (R-hat needs >= 2; one chain never "
                  "counts as converged)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--threads", args->sampler.threads,
                  "Worker threads for the chains (0 = one per chain, up to the cores; the output "
                  "does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--sample-seconds", args->sample_seconds,
                  "Time bound of the sampling in seconds (0 = none); by default it applies to "
                  "the automatic sample count only, given explicitly to --samples too")
      ->check(CLI::NonNegativeNumber)
      ->each([args](const std::string&) { args->sample_seconds_given = true; })
      ->capture_default_str();
  cmd->add_option("--max-rhat", args->sampler.max_rhat,
                  "Convergence criterion: R-hat of every sampled query atom below this")
      ->check(CLI::Range(1.0 + 1e-9, 1e9))
      ->capture_default_str();
  cmd->add_option("--min-ess", args->sampler.min_ess,
                  "Convergence criterion: effective sample size of every sampled query atom at "
                  "least this")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_max_seconds_option(*cmd, args->sampler.max_seconds,
                         "grounding past it is an error; the samplers get what is left and stop "
                         "early, saying so on stderr");
  cmd->add_option("--exact-below", args->sampler.exact_below_bits,
                  "Samplers solve components with at most 2^N states exactly (0 = sample all)")
      ->check(CLI::Range(0, 30))
      ->capture_default_str();
  cmd->add_option("--exact-max-atoms", args->exact.max_component_atoms,
                  "--method exact refuses components with more than 2^N states")
      ->check(CLI::Range(1, 40))
      ->capture_default_str();
  cmd->add_flag("--exact", args->map_exact,
                "With --method map: exact MAP by integer programming (GLPK) instead of "
                "MaxWalkSAT; reports the cost and the gap to the LP bound");
  cmd->add_option("--max-flips", args->map.max_flips, "MaxWalkSAT flips per try")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--tries", args->map.tries, "MaxWalkSAT tries")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--format", args->format, "text (Alchemy's atom probability lines), json, table")
      ->check(CLI::IsMember({"text", "json", "table"}))
      ->capture_default_str();
  cmd->add_option("--precision", args->precision, "Significant digits of probabilities")
      ->check(CLI::Range(1, 17))
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output,
                  "Write the results to FILE (atomically; Alchemy: -r)");
  add_grounding_options(*cmd, args->in);
  add_warning_flags(*cmd, args->warnings);
  cmd->callback([&run, args] { run = [args] { return run_infer(*args); }; });
}

}  // namespace ksmc::cli
