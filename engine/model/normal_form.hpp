#pragma once
/// Normal forms of first-order model formulas, and printing.
/// CNF keeps quantified subformulas (EXIST/FORALL) whole, as opaque literals: they are expanded
/// over their domains only at grounding time.

#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace ksmc::engine {

/// Negation normal form: => and <=> eliminated, negations pushed to atoms/equalities
/// (through quantifiers by duality).
Formula to_nnf(const Formula& f);

/// Conjunctive normal form: a list of clauses, each an Or of literals (Atom/Equal, possibly under
/// one Not) or quantified subformulas in NNF; a clause with one literal is that literal itself.
/// `a => b`: 1 clause, `a <=> b`: 2, `a <=> (b ^ c)`: 3. Tautological clauses are dropped.
std::vector<Formula> to_cnf(const Formula& f);

/// Alchemy's semantics (--weight-split clauses): every formula is replaced by the clauses Alchemy
/// derives from it (alchemy_clauses below), each soft clause with its share of the weight; hard
/// formulas become hard clauses. Source index, location and variables are kept; each clause
/// keeps only the variables it uses (renumbered in their order of first declaration), so it is
/// grounded over its own variables as in Alchemy. Throws std::length_error past 10^6 clauses
/// (or EXIST copies) per formula.
Model split_weights_over_clauses(const Model& model);

/// One clause of Alchemy's clausal form of a formula.
struct AlchemyClause {
  Formula clause;       ///< an Or of literals, or one literal
  double factor = 1.0;  ///< the clause's weight is factor * w / count (-1: a folded conjunction)
};

/// Alchemy's clausal form of one formula (Alchemy 2: ListObj::toCNF, zzcreateClauses and
/// zzappendFormulaClausesToMLN in src/parser/folhelper.h, read for this):
///  - `=>` and `<=>` are eliminated (`a <=> b` = `(a v !b) ^ (!a v b)`) and negations pushed
///    inwards by De Morgan, so `!(a <=> b)` is `(!a ^ b) v (a ^ !b)`: four clauses, two of them
///    tautologies;
///  - a FORALL (after negations are pushed in) is dropped: its variables become free, one
///    grounding of the clause per constant, wherever the FORALL stood;
///  - an EXIST is replaced by the disjunction of its body over every constant of the bound
///    variables' types (the model's final domains), then distributed like any disjunction;
///  - the CNF's unit clauses are folded into one clause, the disjunction of their negations,
///    whose weight is negated (so `2 P ^ Q` is `-2 !P v !Q`); a single unit clause stays as is;
///  - the weight is divided by the number of clauses after folding, tautologies included
///    (Alchemy keeps them; they are left out of `clauses` here because they are always true).
/// `variables` receives the fresh variables of FORALL copies (appended). Hard formulas are
/// not folded: their unit clauses stay hard unit clauses (Alchemy instead gives a folded hard
/// conjunction a finite negative weight).
struct AlchemyClauses {
  std::vector<AlchemyClause> clauses;
  std::size_t count = 0;  ///< the divisor of the weight
};
AlchemyClauses alchemy_clauses(const Model& model, const Formula& f, bool hard,
                               std::vector<Variable>& variables);

/// Fully parenthesized text of a model formula, with the model's predicate, constant and
/// variable names.
std::string print_formula(const Model& model, const WeightedFormula& wf, const Formula& f);
std::string print_formula(const Model& model, const WeightedFormula& wf);

/// A constant as it must be written in a .mln/.db to be read back: as is when it starts
/// upper-case or with a digit and has only letters, digits, `_`, `-` and `'`; else "quoted".
std::string print_constant(const std::string& name);

namespace detail {
/// The clauses of an NNF formula by distributing v over ^ (quantified subformulas are opaque
/// literals), before duplicate literals and tautologies are removed. Throws std::length_error
/// past 10^6 clauses.
std::vector<std::vector<Formula>> distribute(const Formula& nnf);
/// True when one of a, b is the negation of the other.
bool is_negation_of(const Formula& a, const Formula& b);
}  // namespace detail

}  // namespace ksmc::engine
