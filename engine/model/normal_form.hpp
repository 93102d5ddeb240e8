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

/// Alchemy's semantics (--weight-split clauses): every formula is replaced by its CNF clauses,
/// each with weight w / (number of clauses); hard formulas become hard clauses. Source index,
/// location and variables are kept; each clause keeps only the variables it uses (renumbered in
/// their original order), so it is grounded over its own variables as in Alchemy. Tautological
/// formulas (no clauses) are dropped. Throws std::length_error past 10^6 clauses per formula.
Model split_weights_over_clauses(const Model& model);

/// Fully parenthesized text of a model formula, with the model's predicate, constant and
/// variable names.
std::string print_formula(const Model& model, const WeightedFormula& wf, const Formula& f);
std::string print_formula(const Model& model, const WeightedFormula& wf);

/// A constant as it must be written in a .mln/.db to be read back: as is when it starts
/// upper-case or with a digit and has only letters, digits, `_`, `-` and `'`; else "quoted".
std::string print_constant(const std::string& name);

}  // namespace ksmc::engine
