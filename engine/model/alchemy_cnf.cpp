// Alchemy's clausal form of a formula (--weight-split clauses); see alchemy_clauses in
// normal_form.hpp for the rules and where they come from in Alchemy's source.
#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/model/formula_make.hpp"
#include "engine/model/normal_form.hpp"

namespace ksmc::engine {

namespace {

using Op = Formula::Op;
using detail::make_formula;

/// Bound on the literal nodes an EXIST expansion may create for one formula.
constexpr std::size_t kMaxExpansion = 1'000'000;

Formula negated(Formula f) {
  if (f.op == Op::Not) return std::move(f.children.front());
  SourceLoc loc = f.loc;
  return make_formula(Op::Not, {std::move(f)}, loc);
}

/// Negation normal form without quantifiers, the way Alchemy's ListObj::toCNF builds it:
/// FORALL variables become fresh free variables, EXIST becomes a disjunction over the domain.
class Expander {
 public:
  Expander(const Model& model, std::vector<Variable>& variables)
      : model_(model), variables_(variables), subst_(variables.size()) {}

  Formula run(const Formula& f, bool negate) {
    switch (f.op) {
      case Op::Atom:
      case Op::Equal: {
        if (++nodes_ > kMaxExpansion) {
          throw std::length_error("EXIST expansion of the formula has more than " +
                                  std::to_string(kMaxExpansion) + " literals");
        }
        Formula lit = f;
        for (Term& t : lit.terms) {
          if (t.kind == Term::Kind::Variable && t.id < subst_.size() && subst_[t.id]) {
            t = *subst_[t.id];
          }
        }
        return negate ? negated(std::move(lit)) : lit;
      }
      case Op::True:
      case Op::False:
        return make_formula((f.op == Op::True) != negate ? Op::True : Op::False, {}, f.loc);
      case Op::Not:
        return run(f.children.at(0), !negate);
      case Op::And:
      case Op::Or: {
        std::vector<Formula> parts;
        for (const Formula& c : f.children) parts.push_back(run(c, negate));
        return make_formula((f.op == Op::And) != negate ? Op::And : Op::Or, std::move(parts),
                            f.loc);
      }
      case Op::Implies: {
        // a => b is !a v b; its negation a ^ !b.
        const Formula& a = f.children.at(0);
        const Formula& b = f.children.at(1);
        if (!negate) return make_formula(Op::Or, {run(a, true), run(b, false)}, f.loc);
        return make_formula(Op::And, {run(a, false), run(b, true)}, f.loc);
      }
      case Op::Iff: {
        // a <=> b is (a v !b) ^ (!a v b); its negation, by De Morgan, (!a ^ b) v (a ^ !b).
        const Formula& a = f.children.at(0);
        const Formula& b = f.children.at(1);
        if (!negate) {
          return make_formula(Op::And,
                              {make_formula(Op::Or, {run(a, false), run(b, true)}, f.loc),
                               make_formula(Op::Or, {run(a, true), run(b, false)}, f.loc)},
                              f.loc);
        }
        return make_formula(Op::Or,
                            {make_formula(Op::And, {run(a, true), run(b, false)}, f.loc),
                             make_formula(Op::And, {run(a, false), run(b, true)}, f.loc)},
                            f.loc);
      }
      case Op::Exists:
      case Op::Forall:
        return ((f.op == Op::Forall) != negate) ? forall(f, negate) : exists(f, negate);
    }
    throw std::logic_error("alchemy_clauses: unknown formula operator");
  }

 private:
  /// The body with each bound variable renamed to a fresh free variable.
  Formula forall(const Formula& f, bool negate) {
    std::vector<std::optional<Term>> saved;
    for (std::uint32_t v : f.bound) {
      const auto fresh = static_cast<std::uint32_t>(variables_.size());
      variables_.push_back(variables_.at(v));
      saved.push_back(subst_.at(v));
      subst_[v] = Term::var(fresh);
    }
    Formula body = run(f.children.at(0), negate);
    for (std::size_t i = 0; i < f.bound.size(); ++i) subst_[f.bound[i]] = saved[i];
    return body;
  }

  /// The disjunction of the body over every tuple of constants of the bound variables.
  Formula exists(const Formula& f, bool negate) {
    std::vector<const std::vector<ConstId>*> domains;
    std::vector<std::optional<Term>> saved;
    for (std::uint32_t v : f.bound) {
      domains.push_back(&model_.type(variables_.at(v).type).domain);
      saved.push_back(subst_.at(v));
    }
    std::vector<Formula> copies;
    std::vector<std::size_t> digit(f.bound.size(), 0);
    const bool empty = std::any_of(domains.begin(), domains.end(),
                                   [](const std::vector<ConstId>* d) { return d->empty(); });
    while (!empty) {
      for (std::size_t i = 0; i < f.bound.size(); ++i) {
        subst_[f.bound[i]] = Term::constant((*domains[i])[digit[i]]);
      }
      copies.push_back(run(f.children.at(0), negate));
      std::size_t i = f.bound.size();
      while (i > 0 && ++digit[i - 1] == domains[i - 1]->size()) digit[--i] = 0;
      if (i == 0) break;
    }
    for (std::size_t i = 0; i < f.bound.size(); ++i) subst_[f.bound[i]] = saved[i];
    if (copies.empty()) return make_formula(Op::False, {}, f.loc);
    if (copies.size() == 1) return std::move(copies.front());
    return make_formula(Op::Or, std::move(copies), f.loc);
  }

  const Model& model_;
  std::vector<Variable>& variables_;
  std::vector<std::optional<Term>> subst_;  ///< original variable -> constant or fresh variable
  std::size_t nodes_ = 0;
};

Formula clause_formula(std::vector<Formula> lits, SourceLoc loc) {
  if (lits.empty()) return make_formula(Op::False, {}, loc);
  if (lits.size() == 1) return std::move(lits.front());
  return make_formula(Op::Or, std::move(lits), loc);
}

bool is_tautology(const std::vector<Formula>& lits) {
  for (std::size_t i = 0; i < lits.size(); ++i) {
    for (std::size_t j = i + 1; j < lits.size(); ++j) {
      if (detail::is_negation_of(lits[i], lits[j])) return true;
    }
  }
  return false;
}

}  // namespace

AlchemyClauses alchemy_clauses(const Model& model, const Formula& f, bool hard,
                               std::vector<Variable>& variables) {
  Expander expander(model, variables);
  const Formula nnf = expander.run(f, false);
  AlchemyClauses out;
  std::vector<Formula> units;
  for (std::vector<Formula>& raw : detail::distribute(nnf)) {
    // Duplicate literals go first (ListObj::removeRedundantPredicates), so `P v P` is a unit.
    std::vector<Formula> lits;
    for (Formula& lit : raw) {
      if (std::find(lits.begin(), lits.end(), lit) == lits.end()) lits.push_back(std::move(lit));
    }
    if (lits.size() == 1 && !hard) {
      units.push_back(std::move(lits.front()));
      continue;
    }
    ++out.count;
    if (!is_tautology(lits)) out.clauses.push_back({clause_formula(std::move(lits), f.loc), 1.0});
  }
  if (units.size() == 1) {
    ++out.count;
    out.clauses.push_back({std::move(units.front()), 1.0});
  } else if (units.size() > 1) {
    // zzcreateClauses: the unit clauses u1 ^ ... ^ un become the one clause !u1 v ... v !un,
    // whose weight is negated at inference (zzflipWtsOfFlippedClause).
    ++out.count;
    std::vector<Formula> lits;
    for (Formula& u : units) {
      Formula n = negated(std::move(u));
      if (std::find(lits.begin(), lits.end(), n) == lits.end()) lits.push_back(std::move(n));
    }
    if (!is_tautology(lits)) out.clauses.push_back({clause_formula(std::move(lits), f.loc), -1.0});
  }
  return out;
}

}  // namespace ksmc::engine
