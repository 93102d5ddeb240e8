#pragma once
/// Builds the typed Model and its databases from the AST, checking everything that can be
/// checked before grounding. This is the only place in engine/ that reads grammar::ast.

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "engine/model/model.hpp"
#include "grammar/ast.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {

struct BuildOptions {
  /// Weight given to a soft formula written without a weight (Alchemy: 0, to be learned).
  double default_weight = 0.0;
  /// Constants of an explicitly declared domain (`person = {A, B}`) may be extended by formulas
  /// and evidence (Alchemy grows domains); when false, an unknown constant is an error.
  bool extend_declared_domains = true;
  /// The system the model was written for: what its constructs mean (docs/dialects.md).
  grammar::Dialect dialect = grammar::Dialect::Alchemy;
};

struct BuiltModel {
  Model model;
  std::vector<Database> databases;  ///< every database of every evidence file, in order
};

/// Checks and builds. Returns nullopt when any error was reported (all errors are in `diags`).
///
/// Decisions (see tests/engine/model/): declarations are read first, so a formula may use a
/// predicate declared after it; a repeated declaration with the same signature is a warning
/// (`duplicate-declaration`), a different one an error with a note at the first. Domains grow
/// from constants in formulas and evidence (Alchemy); a constant may belong to several types,
/// with a warning (`constant-types`) the first time. A variable's type is that of its argument
/// positions, passed through `=`; a free variable used once in a formula of two or more literals
/// is a warning (`single-variable`), a predicate used nowhere too (`unused-predicate`). Weight
/// `log(0)`/`logx(0)` = -inf stores the negation as hard, +inf the formula as hard. `+` and `*`
/// expand after all evidence is read. Evidence: soft probability 0 or 1 is hard false/true
/// evidence; a lower-case unquoted name is an error (it would be a variable); two true atoms in
/// one `!`/`?` block are an error; a predicate that occurs in a database only with `!` atoms is
/// listed in Database::declared_closed. Not supported yet (located errors): Alchemy functions,
/// pracmln `?x` variables.
std::optional<BuiltModel> build_model(const grammar::ast::MlnFile& mln,
                                      const std::vector<grammar::ast::DbFile>& evidence,
                                      grammar::Diagnostics& diags,
                                      const BuildOptions& options = {});

/// Evidence handed over in pieces (grammar::parse_db_file_pieces): the feed calls the sink with
/// every piece of every database in order and returns false when something could not be read.
using EvidenceFeed = std::function<bool(const grammar::DbPieceSink&)>;
/// build_model with the evidence from a feed, so that the whole evidence need not be parsed
/// before it is built (issue 18: peak memory). Returns nullopt, without a diagnostic of its own,
/// also when the feed returns false.
std::optional<BuiltModel> build_model_fed(const grammar::ast::MlnFile& mln,
                                          const EvidenceFeed& evidence, grammar::Diagnostics& diags,
                                          const BuildOptions& options = {});

/// A resolved query item: a predicate with each argument either fixed or free (nullopt).
struct QueryPattern {
  PredId pred{};
  std::vector<std::optional<ConstId>> args;  ///< empty args vector = all atoms of pred
  /// Per position, the first earlier position that holds the same query variable, or -1:
  /// `friends(x,x)` gives {-1, 0} and matches only atoms whose two arguments are equal.
  /// Empty when no variable repeats.
  std::vector<int> same_as;

  /// True when the atom with these arguments is one this pattern names.
  [[nodiscard]] bool matches(std::span<const ConstId> atom_args) const;
};

/// Resolves `-q` items against the model: unknown predicate, wrong arity and unknown constants
/// are located errors. Variables in items are free positions; a variable that repeats
/// ties its positions together (and must then name positions of one type).
std::optional<std::vector<QueryPattern>> resolve_query(
    const Model& model, const std::vector<grammar::ast::QueryItem>& items,
    grammar::Diagnostics& diags);

}  // namespace ksmc::engine
