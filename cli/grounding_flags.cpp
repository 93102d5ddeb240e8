#include "cli/grounding_flags.hpp"

#include <chrono>

#include "cli/dialect_option.hpp"

namespace ksmc::cli {

void add_input_options(CLI::App& cmd, GroundingFlags& flags, const std::string& model_help) {
  cmd.add_option("model", flags.model, model_help)->required();
  cmd.add_option("-e,--evidence", flags.evidence,
                 "Evidence .db file (repeatable, or comma-separated as in Alchemy)")
      ->delimiter(',');
  cmd.add_option("-q,--query", flags.query,
                 "Query predicates and atoms, e.g. 'Smokes,Friends(Anna,x)' (repeatable)");
  cmd.add_option("--query-file", flags.query_files,
                 "File of query atoms or predicates, one or more a line (repeatable)");
}

void add_grounding_options(CLI::App& cmd, GroundingFlags& flags) {
  cmd.add_option("--weight-split", flags.weight_split,
                 "formula: one feature per ground formula (default); clauses: Alchemy's "
                 "semantics, the weight divided among the formula's CNF clauses")
      ->check(CLI::IsMember({"formula", "clauses"}))
      ->capture_default_str();
  cmd.add_option("--cw", flags.cw, "Closed-world predicates (comma-separated)")->delimiter(',');
  cmd.add_option("--ow", flags.ow, "Open-world predicates (comma-separated)")->delimiter(',');
  add_dialect_option(cmd, flags.dialect);
  cmd.add_option("--max-ground", flags.max_ground,
                 "Stop with an error when a formula would have more candidate groundings")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_flag("--no-unconstrained-query", flags.no_unconstrained_query,
               "Leave out query atoms that are in no ground formula and no block");
}

LoadRequest load_request(std::string_view command, const GroundingFlags& flags) {
  LoadRequest request;
  request.model_path = flags.model;
  request.evidence_paths = flags.evidence;
  request.parse.dialect = resolve_dialect(std::string(command), flags.dialect, flags.model);
  request.build.dialect = request.parse.dialect;
  request.evidence_in_pieces = true;
  return request;
}

GroundSetupRequest setup_request(const GroundingFlags& flags, const TimeBound& bound) {
  GroundSetupRequest request;
  request.evidence_paths = flags.evidence;
  request.query = flags.query;
  request.query_files = flags.query_files;
  request.weight_split_clauses = flags.weight_split == "clauses";
  request.closed_world = flags.cw;
  request.open_world = flags.ow;
  request.max_ground = flags.max_ground;
  request.cancel = interrupt_flag();
  request.deadline = bound.deadline();
  return request;
}

PreparedGrounding load_and_prepare(std::string_view command, const GroundingFlags& flags,
                                   const TimeBound& bound, grammar::SourceManager& sources,
                                   grammar::Diagnostics& diags) {
  PreparedGrounding out;
  const auto fail = [&] {
    print_diagnostics(diags, sources, command);
    out.exit_code = kBadInput;
    return std::move(out);
  };
  auto loaded = load_model(load_request(command, flags), sources, diags);
  if (!loaded) return fail();
  if (interrupt_flag()->load()) {
    out.exit_code = report_interrupted(command, "reading the model");
    return out;
  }
  out.parse_seconds = loaded->parse_seconds;
  const auto t0 = std::chrono::steady_clock::now();
  const double model_seconds = loaded->build_seconds;
  out.setup = prepare_grounding(std::move(*loaded), setup_request(flags, bound), sources, diags);
  if (!out.setup) return fail();
  out.setup->options.include_unconstrained_query_atoms = !flags.no_unconstrained_query;
  out.build_seconds =
      model_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ksmc::cli
