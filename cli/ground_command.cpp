// `ksmc ground MODEL.mln -e EVIDENCE.db -q QUERY [--stats] [--dump text|wcnf] [-o FILE] ...`:
// ground the model against the evidence; print statistics (atoms by kind, features and clauses
// per formula, components, time and memory per phase) or dump the network.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/ground_setup.hpp"
#include "cli/grounding_flags.hpp"
#include "cli/load.hpp"
#include "engine/ground/dump.hpp"
#include "engine/ground/grounder.hpp"
#include "engine/model/model_text.hpp"
#include "fmt/format.h"

#include <sys/resource.h>

namespace ksmc::cli {

namespace {

struct GroundArgs {
  GroundingFlags in;
  bool stats = false;
  std::string dump;
  std::string output;
  double max_seconds = 0;
  WarningFlags warnings;
};

constexpr const char* kGroundCommand = "ksmc ground";

double peak_mb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

std::string stats_text(const grammar::SourceManager& sources, const engine::Model& m,
                       const engine::GroundNetwork& net, double t_parse, double t_build) {
  const engine::GroundStats& st = net.stats();
  std::string out;
  out += fmt::format(
      "atoms: {} in the network ({} query, {} hidden); {} evidence atoms fixed ({} by mutex "
      "blocks); {} unknown atoms in no ground formula left out\n",
      net.num_atoms(), st.query_atoms, st.hidden_atoms, st.evidence_atoms, st.mutex_forced_atoms,
      st.unconstrained_atoms_outside);
  std::uint64_t features = 0, clauses = 0;
  for (auto f : st.features_per_formula) features += f;
  for (auto c : st.clauses_per_formula) clauses += c;
  out += fmt::format("features: {} ({} from formulas, {} soft evidence), clauses: {}, blocks: {}\n",
                     net.num_features(), features, st.soft_evidence_features, net.num_clauses(),
                     net.num_blocks());
  std::size_t largest = 0;
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    largest = std::max(largest, net.component_atoms(c).size());
  }
  out += fmt::format("components: {}, largest {} atoms\n", net.num_components(), largest);
  out += fmt::format("log_constant: {}\n", engine::format_weight(net.log_constant()));
  out += "per formula: features, clauses; groundings (true / false by evidence)\n";
  for (std::size_t i = 0; i < m.formulas.size(); ++i) {
    const engine::WeightedFormula& wf = m.formulas[i];
    std::string where = grammar::format_location(sources, wf.loc);
    if (!wf.expansion.empty()) where += " " + wf.expansion;
    out += fmt::format("  {} {} {}: {} features, {} clauses; {} groundings ({} / {}): {}\n", i + 1,
                       where, wf.hard ? "hard" : engine::format_weight(wf.weight),
                       st.features_per_formula[i], st.clauses_per_formula[i],
                       st.groundings_per_formula[i], st.true_by_evidence_per_formula[i],
                       st.false_by_evidence_per_formula[i], wf.text);
  }
  out +=
      fmt::format("time: parse {:.3f} s, build {:.3f} s, ground {:.3f} s; peak memory {:.1f} MB\n",
                  t_parse, t_build, st.seconds, peak_mb());
  return out;
}

int run_ground(const GroundArgs& args) {
  const TimeBound bound(args.max_seconds);
  grammar::SourceManager sources;
  grammar::Diagnostics diags(args.warnings.options());
  PreparedGrounding prepared = load_and_prepare(kGroundCommand, args.in, bound, sources, diags);
  if (!prepared.setup) return prepared.exit_code;
  auto& setup = prepared.setup;
  const double t_parse = prepared.parse_seconds;
  const double t_build = prepared.build_seconds;
  const engine::Model& model = setup->model;

  std::optional<engine::GroundNetwork> net;
  try {
    net = engine::ground(model, std::move(setup->world), setup->query, setup->options, diags);
  } catch (const engine::GroundingStopped& stop) {
    print_diagnostics(diags, sources, kGroundCommand);
    return report_grounding_stopped(kGroundCommand, stop, sources, args.max_seconds);
  }
  print_diagnostics(diags, sources, kGroundCommand);
  if (!net || diags.has_errors()) return kBadInput;

  std::string dumped;
  try {
    if (args.dump == "text") dumped = engine::dump_text(model, *net);
    if (args.dump == "wcnf") dumped = engine::dump_wcnf(model, *net);
  } catch (const engine::DumpError& e) {
    print_error(kGroundCommand, e.what());
    return kBadInput;
  }
  const std::string stats = stats_text(sources, model, *net, t_parse, t_build);
  if (args.dump.empty()) {
    dumped = stats;
  } else if (args.stats) {
    (args.output.empty() ? std::cerr : std::cout) << stats << std::flush;
  }
  if (interrupt_flag()->load()) return report_interrupted(kGroundCommand, "grounding");
  return write_output(kGroundCommand, args.output, dumped);
}

}  // namespace

void add_ground_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<GroundArgs>();
  auto* cmd = app.add_subcommand(
      "ground", "Ground a model against evidence; print statistics or dump the network");
  add_input_options(*cmd, args->in, "The .mln file");
  cmd->add_flag("--stats", args->stats,
                "Print statistics also with --dump (to stderr when the dump goes to stdout)");
  cmd->add_option("--dump", args->dump, "Write the ground network: text or wcnf")
      ->check(CLI::IsMember({"text", "wcnf"}));
  add_grounding_options(*cmd, args->in);
  cmd->add_option("-o,--output", args->output, "Write the output to FILE (atomically)");
  add_max_seconds_option(*cmd, args->max_seconds,
                         "past it grounding stops with an error saying how far it got");
  add_warning_flags(*cmd, args->warnings);
  cmd->callback([&run, args] { run = [args] { return run_ground(*args); }; });
}

}  // namespace ksmc::cli
