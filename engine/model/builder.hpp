#pragma once
/// Builds the typed Model and its databases from the AST, checking everything that can be
/// checked before grounding. This is the only place in engine/ that reads grammar::ast.

#include <optional>
#include <vector>

#include "engine/model/model.hpp"
#include "grammar/ast.hpp"
#include "grammar/diagnostics.hpp"

namespace ksmc::engine {

struct BuildOptions {
  /// Weight given to a soft formula written without a weight (Alchemy: 0, to be learned).
  double default_weight = 0.0;
  /// Constants of an explicitly declared domain (`person = {A, B}`) may be extended by formulas
  /// and evidence (Alchemy grows domains); when false, an unknown constant is an error.
  bool extend_declared_domains = true;
};

struct BuiltModel {
  Model model;
  std::vector<Database> databases;  ///< every database of every evidence file, in order
};

/// Checks and builds. Returns nullopt when any error was reported (all errors are in `diags`).
std::optional<BuiltModel> build_model(const grammar::ast::MlnFile& mln,
                                      const std::vector<grammar::ast::DbFile>& evidence,
                                      grammar::Diagnostics& diags,
                                      const BuildOptions& options = {});

/// A resolved query item: a predicate with each argument either fixed or free (nullopt).
struct QueryPattern {
  PredId pred{};
  std::vector<std::optional<ConstId>> args;  ///< empty args vector = all atoms of pred
};

/// Resolves `-q` items against the model: unknown predicate, wrong arity and unknown constants
/// are located errors. Variables in items are free positions.
std::optional<std::vector<QueryPattern>> resolve_query(
    const Model& model, const std::vector<grammar::ast::QueryItem>& items,
    grammar::Diagnostics& diags);

}  // namespace ksmc::engine
