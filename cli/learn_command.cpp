// `ksmc learn MODEL.mln -t TRAIN.db [...] -o LEARNED.mln`: weight learning (docs/learning.md).
// Writes the model with the learned weights (declared domains, predicates, one line per formula
// after `+` expansion) so that `ksmc infer LEARNED.mln` reads it unchanged; a summary on stderr,
// with -v the objective and gradient norm at every step.
//
// Exit codes: 0 success; 2 bad input or usage (located); 130 interrupted (nothing written).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include "cli/commands.hpp"
#include "cli/dialect_option.hpp"
#include "cli/load.hpp"
#include "engine/learn/learn.hpp"
#include "fmt/format.h"

namespace ksmc::cli {
namespace {

constexpr int kInterrupted = 130;

struct LearnArgs {
  std::string model;
  std::vector<std::string> train;
  std::string output;
  std::string method = "pll";
  std::vector<std::string> query;
  double prior_mean = 0;
  double prior_stddev = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t max_iterations = 0;
  std::uint64_t seed = 1;
  std::uint32_t samples = engine::LearnOptions{}.samples;
  bool exact = false;
  double max_seconds = 0;
  bool verbose = false;
  std::string dialect;  ///< empty: detected from the model
  WarningFlags warnings;
};

std::string number(double x) {
  if (std::isnan(x)) return "n/a";
  return fmt::format("{:.10g}", x);
}

int run_learn(const LearnArgs& args) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags(args.warnings.options());
  const auto fail = [&] {
    print_diagnostics(diags, sources);
    return kBadInput;
  };
  if (args.train.empty()) {
    std::cerr << "ksmc learn: error: no training database: give -t TRAIN.db (repeatable)\n";
    return kBadInput;
  }
  LoadRequest request;
  request.model_path = args.model;
  request.evidence_paths = args.train;
  request.parse.dialect = resolve_dialect("ksmc learn", args.dialect, args.model);
  request.build.dialect = request.parse.dialect;
  auto loaded = load_model(request, sources, diags);
  if (!loaded) return fail();
  const engine::Model& model = loaded->built.model;
  if (!model.probability_constraints.empty()) {
    // ProbCog fits them after learning; the learned file would silently lose them.
    std::cerr << "ksmc learn: error: probability constraints ('P(F) = p', ProbCog) in learning "
                 "are not supported yet (ksmc infer fits them)\n";
    return kBadInput;
  }

  engine::LearnOptions options;
  options.method = *engine::parse_learn_method(args.method);
  for (const std::string& name : args.query) {
    if (auto p = model.find_predicate(name)) {
      options.query.push_back(*p);
    } else {
      std::cerr << "ksmc learn: error: --query: unknown predicate " << name << '\n';
      return kBadInput;
    }
  }
  options.prior_mean = args.prior_mean;
  options.prior_stddev = args.prior_stddev;
  options.max_iterations = args.max_iterations;
  options.seed = args.seed;
  options.samples = args.samples;
  options.exact_expectations = args.exact;
  options.max_seconds = args.max_seconds;
  options.cancel = interrupt_flag();
  if (std::string err = options.validate(); !err.empty()) {
    std::cerr << "ksmc learn: error: " << err << (err.rfind("query", 0) == 0 ? " (--query)" : "")
              << '\n';
    return kBadInput;
  }

  auto worlds =
      engine::make_training_worlds(model, loaded->mln, loaded->evidence, diags, request.build);
  if (!worlds) return fail();
  // The model's own domains (without the training constants), for the written file.
  grammar::Diagnostics quiet;
  auto declared = engine::build_model(loaded->mln, {}, quiet, request.build);

  engine::LearnProgress progress;
  if (args.verbose) {
    progress = [](const engine::LearnIteration& it) {
      std::cerr << fmt::format("ksmc learn: step {}: objective {}, |gradient| {}\n", it.iteration,
                               number(it.objective), number(it.gradient_norm));
    };
  }
  auto result = engine::learn_weights(model, *worlds, options, diags, progress);
  if (!result) return fail();
  if (interrupt_flag()->load()) {
    std::cerr << "ksmc learn: interrupted; nothing written\n";
    return kInterrupted;
  }
  std::size_t learned = 0, fixed = 0, hard = 0, diverged = 0;
  for (std::size_t i = 0; i < model.formulas.size(); ++i) {
    const engine::WeightedFormula& wf = model.formulas[i];
    learned += result->learned[i];
    fixed += !wf.hard && wf.fixed;
    hard += wf.hard;
    if (result->diverged[i] == 0) continue;
    ++diverged;
    diags.warning("diverging-weight", wf.loc,
                  fmt::format("the weight of {}{} diverges on the training data (they are "
                              "separable: its optimum is at {}infinity); stopped at {}",
                              wf.text, wf.expansion.empty() ? "" : " (" + wf.expansion + ")",
                              result->weights[i] < 0 ? "-" : "+", number(result->weights[i])));
  }
  print_diagnostics(diags, sources);
  if (diags.has_errors()) return kBadInput;
  std::cerr << fmt::format(
      "ksmc learn: {} on {} training database{}: {} weight{} learned, {} fixed, {} hard\n",
      args.method, worlds->size(), worlds->size() == 1 ? "" : "s", learned, learned == 1 ? "" : "s",
      fixed, hard);
  const std::string evals = result->evaluations > 0
                                ? fmt::format("{} evaluation{}, ", result->evaluations,
                                              result->evaluations == 1 ? "" : "s")
                                : std::string();
  std::cerr << fmt::format(
      "ksmc learn: {} after {} iteration{} ({}{:.3f} s): objective {}, "
      "|gradient| {}{}\n",
      result->message, result->iterations, result->iterations == 1 ? "" : "s", evals,
      result->seconds, number(result->objective), number(result->gradient_norm),
      diverged > 0 ? fmt::format(", {} diverging", diverged) : std::string());
  if (args.verbose) {
    std::cerr << fmt::format("ksmc learn: grounding and setup {:.3f} s, optimization {:.3f} s\n",
                             result->setup_seconds, result->seconds - result->setup_seconds);
  }

  std::string text = fmt::format("// weights learned by ksmc learn --method {}\n", args.method);
  text += engine::write_learned_model(model, declared ? &declared->model : nullptr, *result);
  return write_output("ksmc learn", args.output, text);
}

}  // namespace

void add_learn_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<LearnArgs>();
  auto* cmd = app.add_subcommand(
      "learn", "Learn formula weights from training databases; writes the model with them");
  cmd->add_option("model", args->model, "The .mln file (Alchemy: -i)")->required();
  cmd->add_option("-t,--train", args->train,
                  "Training .db file (repeatable or comma-separated; `---` separates several "
                  "databases in one file). Every database is one world, closed-world")
      ->delimiter(',');
  cmd->add_option("-o,--output", args->output,
                  "Write the learned model here (atomically); default: standard output");
  cmd->add_option("--method", args->method,
                  "pll (default, generative pseudo-likelihood), bpll (blocked, for mutex "
                  "predicates), dpll (pseudo-likelihood of the --query atoms), cll (conditional "
                  "likelihood of the --query atoms with MC-SAT; Alchemy -d), perceptron (voted, "
                  "MaxWalkSAT)")
      ->check(CLI::IsMember({"pll", "bpll", "dpll", "cll", "perceptron"}))
      ->capture_default_str();
  cmd->add_option("--query", args->query,
                  "Query predicates for dpll/cll/perceptron (Alchemy: -ne); the others are "
                  "evidence")
      ->delimiter(',');
  cmd->add_option("--prior-mean", args->prior_mean, "Mean of the Gaussian prior on every weight")
      ->capture_default_str();
  cmd->add_option("--prior-stddev", args->prior_stddev,
                  "Standard deviation of the Gaussian prior (default 100 for pll/bpll/dpll, 2 for "
                  "cll/perceptron, as Alchemy; 'inf' for none)");
  cmd->add_option("--max-iterations", args->max_iterations,
                  "L-BFGS iterations, Newton steps or perceptron epochs (default 1000 for "
                  "L-BFGS, 100 otherwise)");
  cmd->add_option("--seed", args->seed, "Random seed of MC-SAT and MaxWalkSAT")
      ->capture_default_str();
  cmd->add_option("--samples", args->samples, "cll: MC-SAT samples per step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--exact", args->exact,
                "cll: exact expected counts (connected components of at most 20 atoms) and "
                "L-BFGS instead of MC-SAT");
  cmd->add_option("--max-seconds", args->max_seconds,
                  "Stop after this long with the best weights so far (0 = no bound)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-v,--verbose", args->verbose,
                "The objective and the gradient norm at every step (L-BFGS: every evaluation)");
  add_dialect_option(*cmd, args->dialect);
  add_warning_flags(*cmd, args->warnings);
  cmd->callback([&run, args] { run = [args] { return run_learn(*args); }; });
}

}  // namespace ksmc::cli
