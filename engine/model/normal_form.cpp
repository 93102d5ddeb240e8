#include "engine/model/normal_form.hpp"
#include "engine/model/formula_make.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>
#include <utility>

namespace ksmc::engine {

namespace {

using Op = Formula::Op;
using detail::make_formula;

/// Upper bound on the clauses one formula may produce; distributing v over ^ is exponential and a
/// formula past this is rejected rather than exhausting memory.
constexpr std::size_t kMaxClauses = 1'000'000;

Formula constant(bool value, SourceLoc loc) {
  return make_formula(value ? Op::True : Op::False, {}, loc);
}

/// n-ary And/Or with flattening and simplification by the constants True/False.
Formula junction(Op op, std::vector<Formula> parts, SourceLoc loc) {
  const Op absorbing = op == Op::And ? Op::False : Op::True;
  const Op neutral = op == Op::And ? Op::True : Op::False;
  std::vector<Formula> out;
  for (Formula& p : parts) {
    if (p.op == absorbing) return constant(absorbing == Op::True, loc);
    if (p.op == neutral) continue;
    if (p.op == op) {
      for (Formula& c : p.children) out.push_back(std::move(c));
    } else {
      out.push_back(std::move(p));
    }
  }
  if (out.empty()) return constant(neutral == Op::True, loc);
  if (out.size() == 1) return std::move(out.front());
  return make_formula(op, std::move(out), loc);
}

Formula nnf(const Formula& f, bool negate);

Formula nnf_binary(Op op, const Formula& a, bool neg_a, const Formula& b, bool neg_b,
                   SourceLoc loc) {
  std::vector<Formula> parts;
  parts.push_back(nnf(a, neg_a));
  parts.push_back(nnf(b, neg_b));
  return junction(op, std::move(parts), loc);
}

/// NNF of f (negate=false) or of !f (negate=true).
Formula nnf(const Formula& f, bool negate) {
  switch (f.op) {
    case Op::Atom:
    case Op::Equal:
      if (!negate) return f;
      return make_formula(Op::Not, {f}, f.loc);
    case Op::True:
    case Op::False:
      return constant((f.op == Op::True) != negate, f.loc);
    case Op::Not:
      return nnf(f.children.at(0), !negate);
    case Op::And:
    case Op::Or: {
      // De Morgan: !(a ^ b) = !a v !b.
      Op op = (f.op == Op::And) != negate ? Op::And : Op::Or;
      std::vector<Formula> parts;
      for (const Formula& c : f.children) parts.push_back(nnf(c, negate));
      return junction(op, std::move(parts), f.loc);
    }
    case Op::Implies: {
      const Formula& a = f.children.at(0);
      const Formula& b = f.children.at(1);
      // a => b = !a v b;  !(a => b) = a ^ !b.
      if (!negate) return nnf_binary(Op::Or, a, true, b, false, f.loc);
      return nnf_binary(Op::And, a, false, b, true, f.loc);
    }
    case Op::Iff: {
      const Formula& a = f.children.at(0);
      const Formula& b = f.children.at(1);
      // a <=> b = (!a v b) ^ (a v !b);  !(a <=> b) = (a v b) ^ (!a v !b).
      std::vector<Formula> parts;
      if (!negate) {
        parts.push_back(nnf_binary(Op::Or, a, true, b, false, f.loc));
        parts.push_back(nnf_binary(Op::Or, a, false, b, true, f.loc));
      } else {
        parts.push_back(nnf_binary(Op::Or, a, false, b, false, f.loc));
        parts.push_back(nnf_binary(Op::Or, a, true, b, true, f.loc));
      }
      return junction(Op::And, std::move(parts), f.loc);
    }
    case Op::Exists:
    case Op::Forall: {
      // Duality: !EXIST x (g) = FORALL x (!g).
      Formula body = nnf(f.children.at(0), negate);
      if (body.op == Op::True || body.op == Op::False) return body;
      Formula q = make_formula((f.op == Op::Exists) != negate ? Op::Exists : Op::Forall, {}, f.loc);
      q.bound = f.bound;
      q.children.push_back(std::move(body));
      return q;
    }
  }
  throw std::logic_error("to_nnf: unknown formula operator");
}

using Clause = std::vector<Formula>;
using detail::is_negation_of;

/// Clauses of an NNF formula (before duplicate/tautology clean-up).
std::vector<Clause> clauses_of(const Formula& f) {
  switch (f.op) {
    case Op::True:
      return {};
    case Op::False:
      return {Clause{}};
    case Op::And: {
      std::vector<Clause> out;
      for (const Formula& c : f.children) {
        std::vector<Clause> part = clauses_of(c);
        for (Clause& cl : part) out.push_back(std::move(cl));
        if (out.size() > kMaxClauses) break;
      }
      if (out.size() > kMaxClauses) {
        throw std::length_error("formula has more than " + std::to_string(kMaxClauses) +
                                " clauses in conjunctive normal form");
      }
      return out;
    }
    case Op::Or: {
      // Distribute: the clauses of (A1 ^ A2) v (B1 ^ B2) are Ai v Bj for all i, j.
      std::vector<Clause> acc{Clause{}};
      for (const Formula& c : f.children) {
        std::vector<Clause> part = clauses_of(c);
        if (acc.size() * part.size() > kMaxClauses) {
          throw std::length_error("formula has more than " + std::to_string(kMaxClauses) +
                                  " clauses in conjunctive normal form");
        }
        std::vector<Clause> next;
        next.reserve(acc.size() * part.size());
        for (const Clause& left : acc) {
          for (const Clause& right : part) {
            Clause merged = left;
            merged.insert(merged.end(), right.begin(), right.end());
            next.push_back(std::move(merged));
          }
        }
        acc = std::move(next);
      }
      return acc;
    }
    default:  // literal or quantified subformula (opaque)
      return {Clause{f}};
  }
}

void collect_variables(const Formula& f, std::vector<bool>& used) {
  for (const Term& t : f.terms) {
    if (t.kind == Term::Kind::Variable && t.id < used.size()) used[t.id] = true;
  }
  for (std::uint32_t v : f.bound) {
    if (v < used.size()) used[v] = true;
  }
  for (const Formula& c : f.children) collect_variables(c, used);
}

void renumber_variables(Formula& f, const std::vector<std::uint32_t>& map) {
  for (Term& t : f.terms) {
    if (t.kind == Term::Kind::Variable) t.id = map.at(t.id);
  }
  for (std::uint32_t& v : f.bound) v = map.at(v);
  for (Formula& c : f.children) renumber_variables(c, map);
}

bool plain_constant_name(const std::string& s) {
  if (s.empty()) return false;
  const unsigned char first = static_cast<unsigned char>(s.front());
  if (!(std::isupper(first) || std::isdigit(first))) return false;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '\'')) return false;
  }
  return true;
}

std::string print_term(const Model& model, const WeightedFormula& wf, const Term& t) {
  if (t.kind == Term::Kind::Variable) {
    if (t.id < wf.variables.size()) return wf.variables[t.id].name;
    return "v" + std::to_string(t.id);
  }
  return print_constant(model.constants.name(make_id<ConstId>(t.id)));
}

void print(const Model& model, const WeightedFormula& wf, const Formula& f, std::string& out) {
  switch (f.op) {
    case Op::Atom: {
      out += index(f.pred) < model.predicates.size() ? model.predicate(f.pred).name
                                                     : "p" + std::to_string(index(f.pred));
      out += '(';
      for (std::size_t i = 0; i < f.terms.size(); ++i) {
        if (i > 0) out += ',';
        out += print_term(model, wf, f.terms[i]);
      }
      out += ')';
      return;
    }
    case Op::Equal:
      out += '(' + print_term(model, wf, f.terms.at(0)) + " = " +
             print_term(model, wf, f.terms.at(1)) + ')';
      return;
    case Op::True:
      out += "<true>";
      return;
    case Op::False:
      out += "<false>";
      return;
    case Op::Not: {
      out += '!';
      const Formula& c = f.children.at(0);
      // Only a quantifier needs parentheses here: connectives and equalities print their own.
      if (c.op != Op::Exists && c.op != Op::Forall) {
        print(model, wf, c, out);
      } else {
        out += '(';
        print(model, wf, c, out);
        out += ')';
      }
      return;
    }
    case Op::And:
    case Op::Or:
    case Op::Implies:
    case Op::Iff: {
      const char* sep = f.op == Op::And       ? " ^ "
                        : f.op == Op::Or      ? " v "
                        : f.op == Op::Implies ? " => "
                                              : " <=> ";
      out += '(';
      for (std::size_t i = 0; i < f.children.size(); ++i) {
        if (i > 0) out += sep;
        print(model, wf, f.children[i], out);
      }
      out += ')';
      return;
    }
    case Op::Exists:
    case Op::Forall: {
      out += f.op == Op::Exists ? "EXIST " : "FORALL ";
      for (std::size_t i = 0; i < f.bound.size(); ++i) {
        if (i > 0) out += ',';
        std::uint32_t v = f.bound[i];
        out += v < wf.variables.size() ? wf.variables[v].name : "v" + std::to_string(v);
      }
      const Formula& body = f.children.at(0);
      const bool own_parens = body.op == Op::And || body.op == Op::Or || body.op == Op::Implies ||
                              body.op == Op::Iff || body.op == Op::Equal;
      out += own_parens ? " " : " (";
      print(model, wf, body, out);
      if (!own_parens) out += ')';
      return;
    }
  }
}

}  // namespace

bool detail::is_negation_of(const Formula& a, const Formula& b) {
  return (a.op == Op::Not && a.children.front() == b) ||
         (b.op == Op::Not && b.children.front() == a);
}

std::vector<std::vector<Formula>> detail::distribute(const Formula& nnf) { return clauses_of(nnf); }

std::string print_constant(const std::string& name) {
  if (plain_constant_name(name)) return name;
  std::string out = "\"";
  for (char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

Formula to_nnf(const Formula& f) { return nnf(f, false); }

std::vector<Formula> to_cnf(const Formula& f) {
  std::vector<Formula> out;
  for (Clause& clause : clauses_of(to_nnf(f))) {
    Clause lits;
    bool tautology = false;
    for (Formula& lit : clause) {
      if (std::find(lits.begin(), lits.end(), lit) != lits.end()) continue;
      for (const Formula& other : lits) {
        if (is_negation_of(lit, other)) tautology = true;
      }
      lits.push_back(std::move(lit));
    }
    if (tautology) continue;
    if (lits.empty()) {
      out.push_back(constant(false, f.loc));
    } else if (lits.size() == 1) {
      out.push_back(std::move(lits.front()));
    } else {
      out.push_back(make_formula(Op::Or, std::move(lits), f.loc));
    }
  }
  return out;
}

Model split_weights_over_clauses(const Model& model) {
  Model out = model;
  out.formulas.clear();
  for (const WeightedFormula& wf : model.formulas) {
    std::vector<Variable> variables = wf.variables;
    AlchemyClauses ac = alchemy_clauses(model, wf.formula, wf.hard, variables);
    const double share = ac.count == 0 ? 0.0 : wf.weight / static_cast<double>(ac.count);
    for (AlchemyClause& clause : ac.clauses) {
      WeightedFormula c;
      c.hard = wf.hard;
      c.fixed = wf.fixed;
      c.has_weight = wf.has_weight;
      c.weight = wf.hard ? wf.weight : clause.factor * share;
      c.loc = wf.loc;
      c.source_index = wf.source_index;
      c.expansion = wf.expansion;
      c.text = wf.text;
      // Keep only the variables the clause uses (Alchemy grounds each clause over its own
      // variables), renumbered in their original order.
      std::vector<bool> used(variables.size(), false);
      collect_variables(clause.clause, used);
      std::vector<std::uint32_t> map(variables.size(), 0);
      for (std::size_t v = 0; v < variables.size(); ++v) {
        if (!used[v]) continue;
        map[v] = static_cast<std::uint32_t>(c.variables.size());
        c.variables.push_back(variables[v]);
      }
      renumber_variables(clause.clause, map);
      c.formula = std::move(clause.clause);
      out.formulas.push_back(std::move(c));
    }
  }
  return out;
}

std::string print_formula(const Model& model, const WeightedFormula& wf, const Formula& f) {
  std::string out;
  print(model, wf, f, out);
  return out;
}

std::string print_formula(const Model& model, const WeightedFormula& wf) {
  return print_formula(model, wf, wf.formula);
}

}  // namespace ksmc::engine
