#pragma once
/// Internal to grammar/: statement shapes of other MLN systems (docs/dialects.md) and what they
/// become in the AST.
///  - RockIt/Tuffy `conf: clause`: a formula whose weight is read per grounding from `conf`.
///  - RockIt `|x, y| clause <= 1`: for every binding of the other variables, at most one binding
///    of x, y makes the clause's condition hold (see cardinality_formula).
///  - LoMRF `[w] head :- body [.]`: a definite clause, `w body => head`, plus LoMRF's predicate
///    completion over all clauses of one head (complete_definitions).

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/scan.hpp"

namespace ksmc::grammar::detail {

struct DialectShape {
  enum class Kind { None, WeightVariable, Cardinality, DefiniteClause, ProbabilityConstraint };
  Kind kind = Kind::None;
  std::size_t at = 0;  ///< offset of the construct (`conf:`, `|`, `:-`)
  std::string weight_variable;
  std::vector<std::string> variables;  ///< cardinality: the counted variables
  std::string relation;                ///< cardinality: "<=", ">=" or "="
  long long bound = 0;                 ///< cardinality: n
  double probability = 0;              ///< probability constraint: p
  std::string probability_text;        ///< p as written (empty when it is not a number)
  std::size_t bound_at = 0;            ///< offset of n
  /// WeightVariable and Cardinality: the clause; DefiniteClause: `[w] head` and `body [.]`;
  /// ProbabilityConstraint (`P(F) = p`): F, and p in `second`.
  StatementRange first, second;
};

/// The shape of one blanked statement, Kind::None for an ordinary statement. Throws nothing;
/// a malformed cardinality constraint is Kind::None (the scanner then reports the '|').
DialectShape find_dialect_shape(std::string_view text, StatementRange r);

/// `|x| C <= 1` as the hard formula `!(P(x) ^ P(x2)) v x = x2` where P is the clause's condition
/// (the atoms of its negative literals and the disjunction of its positive literals), x2 a
/// fresh copy of x. Returns an error message for what is not supported (other bounds).
std::optional<std::string> cardinality_formula(const DialectShape& shape, ast::FormulaDecl& decl);

/// `[w] head :- body [.]`, head and body parsed as formula declarations: checks the shape (one
/// positive atom for the head, a conjunction of literals for the body) and returns the formula
/// `w body => head` (hard when the body ends with '.'), with `definite_head`/`definite_body`
/// kept for the completion; or an error message and the location it is about.
struct DefiniteResult {
  std::optional<ast::FormulaDecl> decl;
  std::string error;
  SourceLoc error_loc;
};
DefiniteResult definite_clause(ast::FormulaDecl head, ast::FormulaDecl body);

/// LoMRF's predicate completion, decomposed form: for the definite clauses of one head (same
/// predicate and the same argument shape up to variable names), the hard formula
/// `head => body1 v ... v bodyn`, with the variables only in a body existentially quantified;
/// also turns `w body => head` into `w (EXIST z body) => head` for such variables. Appended to
/// `file` after the other statements.
void complete_definitions(ast::MlnFile& file);

/// pracmln's PRAC grammar: in a file whose formulas use `?x` variables, the other lower-case
/// names in formulas are constants (`shape(?c, box)`).
void apply_prac_grammar(ast::MlnFile& file);
/// The first pracmln `?x` variable of the file's formulas (its location and name): in another
/// dialect than pracmln that is an error, since the PRAC grammar changes what the file's other
/// lower-case names mean.
std::optional<std::pair<SourceLoc, std::string>> prac_variable_outside_pracmln(
    const ast::MlnFile& file);

}  // namespace ksmc::grammar::detail
