#pragma once
/// Internal to the grounder: the per-model analysis of each weighted formula, done once per model
/// (engine::Grounder keeps it): its free variables and its first-order CNF clauses (engine::to_cnf)
/// as flat literal lists, used both to find the bindings that can falsify the formula (joins over
/// the evidence) and to emit the ground clauses.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace ksmc::engine::detail {

/// One literal of a first-order clause.
struct FoLiteral {
  enum class Kind : std::uint8_t { Atom, Equal, Quantified };
  Kind kind = Kind::Atom;
  bool negated = false;
  PredId pred{};                    ///< Atom
  std::vector<Term> terms;          ///< Atom arguments; Equal: the two sides
  const Formula* sub = nullptr;     ///< Quantified: the NNF subformula (owned by the formula)
  std::vector<std::uint32_t> vars;  ///< distinct free variables the literal uses
};

struct FoClause {
  std::vector<FoLiteral> lits;
  std::vector<std::uint32_t> vars;  ///< distinct free variables of the clause
  bool has_quantifier = false;
};

/// A weighted formula prepared for grounding. Not copyable: literals point into its storage.
struct PreparedFormula {
  std::uint32_t index = 0;               ///< into Model::formulas
  std::vector<std::uint32_t> free_vars;  ///< universally quantified variables, ascending
  /// CNF of the formula (analysis, and emission when the weight is >= 0 or the formula is hard).
  std::vector<FoClause> pos;
  /// CNF of its negation (emission of sign-normalized features, weight < 0).
  std::vector<FoClause> neg;
  /// Emission uses `neg` (soft formula with negative weight: stored as !F with -w).
  bool negated = false;
  /// The analysis found no usable clause structure (CNF too large or too many clauses): the
  /// bindings are enumerated over the free variables' domains, without joins.
  bool enumerate_all = false;
  /// The CNF could not be built: emission evaluates the formula tree (`tree_fallback`).
  bool tree_fallback = false;
  std::string note;  ///< why a fallback was taken (for statistics)

  PreparedFormula() = default;
  PreparedFormula(const PreparedFormula&) = delete;
  PreparedFormula& operator=(const PreparedFormula&) = delete;
  PreparedFormula(PreparedFormula&&) = default;
  PreparedFormula& operator=(PreparedFormula&&) = default;

 private:
  friend std::vector<PreparedFormula> prepare_formulas(const Model& model);
  std::vector<Formula> storage_;  ///< CNF clauses, pos then neg; FoLiteral::sub points here
};

/// Analyses every formula of the model.
std::vector<PreparedFormula> prepare_formulas(const Model& model);

/// Free variables of f given the variables already bound by enclosing quantifiers (ascending,
/// distinct), appended to `out`.
void free_variables(const Formula& f, std::vector<std::uint32_t>& out);

}  // namespace ksmc::engine::detail
