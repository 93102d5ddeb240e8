#pragma once
// Test helpers for the grounder: models from .mln/.db text, and two independent brute-force
// computations -- over all worlds of the model (MLN semantics straight from the definition) and
// over all states of a ground network -- to check log_constant + log Z against the definition.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/ground/grounder.hpp"
#include "engine/model/builder.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/source.hpp"

namespace ksmc::engine::testing {

/// A model and its first database, parsed and built from text; `ok` false on errors (rendered
/// into `errors`).
struct TextModel {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  BuiltModel built;
  bool ok = false;
  std::string errors;
  [[nodiscard]] const Model& model() const { return built.model; }
  [[nodiscard]] const Database& db() const { return built.databases.at(0); }
};
std::unique_ptr<TextModel> load_text(const std::string& mln, const std::string& db);
std::unique_ptr<TextModel> load_files(const std::string& mln_path, const std::string& db_path);

/// Resolves a query list ("Smokes,Friends(Anna,x)"); empty on error.
std::vector<QueryPattern> query(TextModel& m, const std::string& text);

/// Result of grounding plus the rendered diagnostics.
struct Grounded {
  std::optional<GroundNetwork> net;
  std::string errors;
};
Grounded ground_text(TextModel& m, const std::vector<QueryPattern>& q,
                     const GroundOptions& options = {});

/// log sum over all worlds consistent with the evidence (every atom not fixed by it varies:
/// open-world atoms, `?` and soft atoms; mutex blocks and hard formulas must hold) of
/// exp(sum_i w_i n_i + soft evidence terms). Uses the same world assumptions as the grounder
/// (closed: predicates with evidence or declared closed, unless queried or in open_world).
double brute_force_log_sum(const Model& model, const Database& db,
                           const std::vector<QueryPattern>& q, const GroundOptions& options);

/// log Z of the network by enumeration of its atoms (blocks and hard features respected),
/// plus log_constant().
double network_log_sum(const GroundNetwork& net);

/// Names of the network's atoms, sorted.
std::vector<std::string> atom_names(const Model& model, const GroundNetwork& net);

}  // namespace ksmc::engine::testing
