#include "engine/ground/prepared_formula.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/model/normal_form.hpp"

namespace ksmc::engine::detail {

namespace {

using Op = Formula::Op;

/// Past this many CNF clauses, deduplicating bindings across clauses costs more than it saves:
/// the bindings are enumerated over the domains instead.
constexpr std::size_t kMaxAnalysisClauses = 32;

void collect_free(const Formula& f, std::vector<std::uint32_t>& bound,
                  std::vector<std::uint32_t>& out) {
  for (const Term& t : f.terms) {
    if (t.kind != Term::Kind::Variable) continue;
    if (std::find(bound.begin(), bound.end(), t.id) != bound.end()) continue;
    out.push_back(t.id);
  }
  const std::size_t mark = bound.size();
  bound.insert(bound.end(), f.bound.begin(), f.bound.end());
  for (const Formula& c : f.children) collect_free(c, bound, out);
  bound.resize(mark);
}

void sort_unique(std::vector<std::uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

FoLiteral make_literal(const Formula& lit) {
  FoLiteral out;
  const Formula* f = &lit;
  if (f->op == Op::Not && (f->children.at(0).op == Op::Atom || f->children.at(0).op == Op::Equal)) {
    out.negated = true;
    f = &f->children[0];
  }
  switch (f->op) {
    case Op::Atom:
      out.kind = FoLiteral::Kind::Atom;
      out.pred = f->pred;
      out.terms = f->terms;
      break;
    case Op::Equal:
      out.kind = FoLiteral::Kind::Equal;
      out.terms = f->terms;
      break;
    default:  // a quantified subformula (or anything else to_cnf kept whole)
      out.kind = FoLiteral::Kind::Quantified;
      out.negated = false;
      out.sub = &lit;
      break;
  }
  free_variables(lit, out.vars);
  sort_unique(out.vars);
  return out;
}

FoClause make_clause(const Formula& c) {
  FoClause out;
  if (c.op == Op::False) return out;  // the empty clause
  if (c.op == Op::Or) {
    for (const Formula& lit : c.children) out.lits.push_back(make_literal(lit));
  } else {
    out.lits.push_back(make_literal(c));
  }
  for (const FoLiteral& l : out.lits) {
    out.vars.insert(out.vars.end(), l.vars.begin(), l.vars.end());
    if (l.kind == FoLiteral::Kind::Quantified) out.has_quantifier = true;
  }
  sort_unique(out.vars);
  return out;
}

}  // namespace

void free_variables(const Formula& f, std::vector<std::uint32_t>& out) {
  std::vector<std::uint32_t> bound;
  collect_free(f, bound, out);
}

std::vector<PreparedFormula> prepare_formulas(const Model& model) {
  std::vector<PreparedFormula> out;
  out.reserve(model.formulas.size());
  for (std::size_t i = 0; i < model.formulas.size(); ++i) {
    const WeightedFormula& wf = model.formulas[i];
    PreparedFormula pf;
    pf.index = static_cast<std::uint32_t>(i);
    free_variables(wf.formula, pf.free_vars);
    sort_unique(pf.free_vars);
    pf.negated = !wf.hard && wf.weight < 0;
    std::size_t npos = 0;
    try {
      pf.storage_ = to_cnf(wf.formula);
      npos = pf.storage_.size();
      if (pf.negated) {
        Formula n;
        n.op = Op::Not;
        n.loc = wf.formula.loc;
        n.children.push_back(wf.formula);
        std::vector<Formula> neg = to_cnf(n);
        for (Formula& c : neg) pf.storage_.push_back(std::move(c));
      }
    } catch (const std::length_error& e) {
      pf.storage_.clear();
      pf.enumerate_all = true;
      pf.tree_fallback = true;
      pf.note = e.what();
      out.push_back(std::move(pf));
      continue;
    }
    for (std::size_t c = 0; c < pf.storage_.size(); ++c) {
      (c < npos ? pf.pos : pf.neg).push_back(make_clause(pf.storage_[c]));
    }
    if (pf.pos.size() > kMaxAnalysisClauses) {
      pf.enumerate_all = true;
      pf.note = std::to_string(pf.pos.size()) + " CNF clauses: bindings enumerated over domains";
    }
    out.push_back(std::move(pf));
  }
  return out;
}

}  // namespace ksmc::engine::detail
