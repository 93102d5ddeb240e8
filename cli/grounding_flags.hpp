#pragma once
/// The options `ground` and `infer` share: the model, evidence and query, and how the model is
/// grounded (weight split, world assumptions, dialect, bounds). One definition, so the two
/// commands read and document them alike.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cli/common.hpp"
#include "cli/ground_setup.hpp"
#include "cli/load.hpp"

namespace ksmc::cli {

struct GroundingFlags {
  std::string model;
  std::vector<std::string> evidence;
  std::vector<std::string> query;
  std::vector<std::string> query_files;
  std::string weight_split = "formula";
  std::vector<std::string> cw, ow;
  std::string dialect;  ///< empty: detected from the model
  std::uint64_t max_ground = engine::GroundOptions{}.max_ground;
  bool no_unconstrained_query = false;
};

/// The model positional, -e, -q and --query-file (listed first in --help).
void add_input_options(CLI::App& cmd, GroundingFlags& flags, const std::string& model_help);
/// --weight-split, --cw, --ow, --dialect, --max-ground, --no-unconstrained-query.
void add_grounding_options(CLI::App& cmd, GroundingFlags& flags);

/// What load_model reads, with the dialect resolved for `command`'s messages.
LoadRequest load_request(std::string_view command, const GroundingFlags& flags);
/// What prepare_grounding needs, stopping at SIGINT/SIGTERM or at the bound's deadline.
GroundSetupRequest setup_request(const GroundingFlags& flags, const TimeBound& bound);

/// A model read, built and prepared for grounding, or the exit code when that failed.
struct PreparedGrounding {
  std::optional<GroundSetup> setup;  ///< empty: return exit_code
  int exit_code = kOk;
  double parse_seconds = 0;  ///< reading the files
  double build_seconds = 0;  ///< building the model and the grounding setup
};
/// load_model and prepare_grounding as `command` does them: on bad input the diagnostics are
/// printed (exit code kBadInput); an interrupt while reading gives kInterrupted.
PreparedGrounding load_and_prepare(std::string_view command, const GroundingFlags& flags,
                                   const TimeBound& bound, grammar::SourceManager& sources,
                                   grammar::Diagnostics& diags);

}  // namespace ksmc::cli
