// Alchemy's clausal form (--weight-split clauses): hand-written expectations for small cases,
// and random formulas compared with an independent re-implementation of Alchemy's procedure
// (ListObj::toCNF + zzcreateClauses) on a test-local string tree. Both clause sets are compared
// through the log-weight they give every world of the 10 ground atoms (tolerance 1e-9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "engine/model/normal_form.hpp"
#include "tests/engine/model/formula_helpers.hpp"

namespace ksmc::engine {
namespace {

using Op = Formula::Op;

/// type t = {A, B}; predicates a(t), b(t), c(t), d(t, t); variables x, y, z of type t.
struct Fixture {
  Model model;
  std::vector<Variable> vars;
  Fixture() : model(test::small_model()) {
    for (const char* v : {"x", "y", "z"}) vars.push_back(Variable{v, make_id<TypeId>(0)});
  }
  /// The model with one formula, split.
  Model split(const Formula& f, double w, bool hard = false) const {
    Model m = model;
    WeightedFormula wf;
    wf.formula = f;
    wf.variables = vars;
    wf.weight = w;
    wf.hard = hard;
    m.formulas = {wf};
    return split_weights_over_clauses(m);
  }
};

using test::atom;
using test::node;
Formula quant(Op op, std::uint32_t var, Formula body) {
  Formula f = node(op, {std::move(body)});
  f.bound = {var};
  return f;
}
const Term X = Term::var(0), Y = Term::var(1);
const Formula ax = atom(0, {X}), bx = atom(1, {X}), cx = atom(2, {X});

std::string format_weight_for_test(double w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", w);
  return buf;
}

std::vector<std::string> texts(const Model& m) {
  std::vector<std::string> out;
  for (const WeightedFormula& wf : m.formulas) {
    out.push_back(format_weight_for_test(wf.weight) + " " + print_formula(m, wf));
  }
  return out;
}

TEST(AlchemyCnf, ConjunctionOfUnitsIsFoldedIntoOneNegatedClause) {
  Fixture fx;
  EXPECT_EQ(texts(fx.split(node(Op::And, {ax, bx}), 2.0)),
            (std::vector<std::string>{"-2 (!a(x) v !b(x))"}));
}

TEST(AlchemyCnf, SingleUnitClauseStaysAndSharesTheWeight) {
  Fixture fx;
  EXPECT_EQ(texts(fx.split(node(Op::And, {ax, node(Op::Or, {bx, cx})}), 1.0)),
            (std::vector<std::string>{"0.5 (b(x) v c(x))", "0.5 a(x)"}));
}

TEST(AlchemyCnf, UnitsAreFoldedNextToLongerClauses) {
  Fixture fx;
  // a ^ b ^ (c v d(x,y)): two clauses after folding, each 3/2, the folded one negated.
  Formula f = node(Op::And, {ax, bx, node(Op::Or, {cx, atom(3, {X, Y})})});
  EXPECT_EQ(texts(fx.split(f, 3.0)),
            (std::vector<std::string>{"1.5 (c(x) v d(x,y))", "-1.5 (!a(x) v !b(x))"}));
}

TEST(AlchemyCnf, ExistIsExpandedOverTheDomainAndDistributed) {
  Fixture fx;
  // EXIST y (d(x,y) ^ a(y)) = (d(x,A) ^ a(A)) v (d(x,B) ^ a(B)): four clauses of w/4.
  Formula f = quant(Op::Exists, 1, node(Op::And, {atom(3, {X, Y}), atom(0, {Y})}));
  EXPECT_EQ(texts(fx.split(f, 1.0)), (std::vector<std::string>{
                                         "0.25 (d(x,A) v d(x,B))",
                                         "0.25 (d(x,A) v a(B))",
                                         "0.25 (a(A) v d(x,B))",
                                         "0.25 (a(A) v a(B))",
                                     }));
}

TEST(AlchemyCnf, ForallVariableBecomesFree) {
  Fixture fx;
  Model m = fx.split(node(Op::Implies, {ax, quant(Op::Forall, 1, atom(3, {X, Y}))}), 1.0);
  ASSERT_EQ(m.formulas.size(), 1u);
  EXPECT_EQ(print_formula(m, m.formulas[0]), "(!a(x) v d(x,y))");
  EXPECT_EQ(m.formulas[0].variables.size(), 2u);
}

TEST(AlchemyCnf, NegatedIffCountsItsTwoTautologies) {
  Fixture fx;
  // !(a <=> b) = (!a ^ b) v (a ^ !b): clauses !a v a, !a v !b, b v a, b v !b.
  EXPECT_EQ(texts(fx.split(node(Op::Not, {node(Op::Iff, {ax, bx})}), 1.0)),
            (std::vector<std::string>{"0.25 (!a(x) v !b(x))", "0.25 (b(x) v a(x))"}));
}

TEST(AlchemyCnf, HardConjunctionKeepsHardUnitClauses) {
  Fixture fx;
  Model m = fx.split(node(Op::And, {ax, bx}), 0.0, true);
  ASSERT_EQ(m.formulas.size(), 2u);
  EXPECT_TRUE(m.formulas[0].hard);
  EXPECT_EQ(print_formula(m, m.formulas[0]), "a(x)");
  EXPECT_EQ(print_formula(m, m.formulas[1]), "b(x)");
}

// ---------------------------------------------------------------------------------------------
// The reference: Alchemy's procedure on a string tree, written from the Alchemy source
// independently of engine/model/alchemy_cnf.cpp.

struct R {
  std::string op;                 ///< "lit", "!", "^", "v", "=>", "<=>", "EXIST", "FORALL"
  std::string pred;               ///< lit: predicate name or "="
  std::vector<std::string> args;  ///< lit: variable names or constants
  std::vector<R> kids;
  std::string var;  ///< quantifiers
};

struct Lit {
  bool sign = true;
  std::string pred;
  std::vector<std::string> args;
  bool operator==(const Lit&) const = default;
};
using Cl = std::vector<Lit>;

R from_formula(const Fixture& fx, const Formula& f) {
  R r;
  auto term = [&](const Term& t) {
    return t.kind == Term::Kind::Variable ? fx.vars[t.id].name
                                          : fx.model.constants.name(make_id<ConstId>(t.id));
  };
  switch (f.op) {
    case Op::Atom:
    case Op::Equal:
      r.op = "lit";
      r.pred = f.op == Op::Atom ? fx.model.predicate(f.pred).name : "=";
      for (const Term& t : f.terms) r.args.push_back(term(t));
      return r;
    case Op::Not:
      r.op = "!";
      break;
    case Op::And:
      r.op = "^";
      break;
    case Op::Or:
      r.op = "v";
      break;
    case Op::Implies:
      r.op = "=>";
      break;
    case Op::Iff:
      r.op = "<=>";
      break;
    case Op::Exists:
    case Op::Forall:
      r.op = f.op == Op::Exists ? "EXIST" : "FORALL";
      r.var = fx.vars[f.bound.at(0)].name;
      break;
    default:
      ADD_FAILURE() << "unexpected operator";
  }
  for (const Formula& c : f.children) r.kids.push_back(from_formula(fx, c));
  return r;
}

R mk(std::string op, std::vector<R> kids) {
  R r;
  r.op = std::move(op);
  r.kids = std::move(kids);
  return r;
}

/// ListObj::eliminateImplication, applied everywhere.
R elim(const R& r) {
  if (r.op == "lit") return r;
  if (r.op == "=>") return mk("v", {elim(r.kids[1]), mk("!", {elim(r.kids[0])})});
  if (r.op == "<=>") {
    R a = elim(r.kids[0]), b = elim(r.kids[1]);
    return mk("^", {mk("v", {a, mk("!", {b})}), mk("v", {mk("!", {a}), b})});
  }
  R out = r;
  for (R& k : out.kids) k = elim(k);
  return out;
}

/// ListObj::moveNotInwards: the negation of r.
R not_in(const R& r) {
  if (r.op == "!") return r.kids[0];
  if (r.op == "^" || r.op == "v") {
    R out = mk(r.op == "^" ? "v" : "^", {});
    for (const R& k : r.kids) out.kids.push_back(not_in(k));
    return out;
  }
  if (r.op == "EXIST" || r.op == "FORALL") {
    R out = mk(r.op == "EXIST" ? "FORALL" : "EXIST", {not_in(r.kids[0])});
    out.var = r.var;
    return out;
  }
  return mk("!", {r});
}

void substitute(R& r, const std::string& from, const std::string& to) {
  if ((r.op == "EXIST" || r.op == "FORALL") && r.var == from) return;
  for (std::string& a : r.args) {
    if (a == from) a = to;
  }
  for (R& k : r.kids) substitute(k, from, to);
}

struct Reference {
  int fresh = 0;

  std::vector<Cl> cnf(const R& r) {
    if (r.op == "lit") return {Cl{Lit{true, r.pred, r.args}}};
    if (r.op == "!") {
      if (r.kids[0].op == "lit") return {Cl{Lit{false, r.kids[0].pred, r.kids[0].args}}};
      return cnf(not_in(r.kids[0]));
    }
    if (r.op == "^") {
      std::vector<Cl> out;
      for (const R& k : r.kids) {
        for (Cl& c : cnf(k)) out.push_back(std::move(c));
      }
      return out;
    }
    if (r.op == "v") {
      std::vector<Cl> acc{Cl{}};
      for (const R& k : r.kids) {
        std::vector<Cl> part = cnf(k), next;
        for (const Cl& l : acc) {
          for (const Cl& p : part) {
            Cl m = l;
            m.insert(m.end(), p.begin(), p.end());
            next.push_back(std::move(m));
          }
        }
        acc = std::move(next);
      }
      return acc;
    }
    if (r.op == "FORALL") {
      R body = r.kids[0];
      substitute(body, r.var, r.var + "#" + std::to_string(++fresh));
      return cnf(body);
    }
    if (r.op == "EXIST") {
      R d = mk("v", {});
      for (const char* c : {"A", "B"}) {
        R copy = r.kids[0];
        substitute(copy, r.var, c);
        d.kids.push_back(copy);
      }
      return cnf(d);
    }
    ADD_FAILURE() << "unexpected " << r.op;
    return {};
  }

  /// zzcreateClauses + weights: (clause, weight) pairs, tautologies included.
  std::vector<std::pair<Cl, double>> clauses(const R& r, double w) {
    std::vector<Cl> raw = cnf(elim(r));
    std::vector<Cl> kept;
    Cl units;
    for (const Cl& c : raw) {
      Cl d;
      for (const Lit& l : c) {
        if (std::find(d.begin(), d.end(), l) == d.end()) d.push_back(l);
      }
      if (d.size() > 1) {
        kept.push_back(d);
      } else {
        units.push_back(d[0]);
      }
    }
    bool flipped = units.size() > 1;
    if (flipped) {
      for (Lit& l : units) l.sign = !l.sign;
    }
    if (!units.empty()) kept.push_back(units);
    std::vector<std::pair<Cl, double>> out;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      double share = w / static_cast<double>(kept.size());
      out.emplace_back(kept[i], flipped && i + 1 == kept.size() ? -share : share);
    }
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// Worlds: the 10 ground atoms a(A) a(B) b(A) b(B) c(A) c(B) d(A,A) d(A,B) d(B,A) d(B,B).

int atom_bit(const std::string& pred, const std::vector<std::string>& args) {
  auto c = [](const std::string& s) { return s == "A" ? 0 : 1; };
  if (pred == "d") return 6 + 2 * c(args[0]) + c(args[1]);
  return 2 * (pred[0] - 'a') + c(args[0]);
}

bool lit_true(const Lit& l, const std::map<std::string, std::string>& env, unsigned world) {
  std::vector<std::string> args;
  for (const std::string& a : l.args) args.push_back(env.count(a) ? env.at(a) : a);
  bool v = l.pred == "=" ? args[0] == args[1] : ((world >> atom_bit(l.pred, args)) & 1u) != 0;
  return v == l.sign;
}

/// Sum over the groundings of the clause's variables of w * [clause true].
double clause_score(const Cl& c, double w, unsigned world) {
  std::vector<std::string> vars;
  for (const Lit& l : c) {
    for (const std::string& a : l.args) {
      if (a != "A" && a != "B" && std::find(vars.begin(), vars.end(), a) == vars.end()) {
        vars.push_back(a);
      }
    }
  }
  double total = 0;
  for (unsigned g = 0; g < (1u << vars.size()); ++g) {
    std::map<std::string, std::string> env;
    for (std::size_t i = 0; i < vars.size(); ++i) env[vars[i]] = (g >> i) & 1u ? "B" : "A";
    bool sat = false;
    for (const Lit& l : c) sat = sat || lit_true(l, env, world);
    if (sat) total += w;
  }
  return total;
}

/// An engine clause as a reference clause.
Cl to_cl(const Model& m, const WeightedFormula& wf, const Formula& f) {
  if (f.op == Op::Or) {
    Cl out;
    for (const Formula& k : f.children) {
      Cl one = to_cl(m, wf, k);
      out.insert(out.end(), one.begin(), one.end());
    }
    return out;
  }
  bool sign = f.op != Op::Not;
  const Formula& a = sign ? f : f.children.at(0);
  EXPECT_TRUE(a.op == Op::Atom || a.op == Op::Equal) << print_formula(m, wf, f);
  Lit l{sign, a.op == Op::Atom ? m.predicate(a.pred).name : "=", {}};
  for (const Term& t : a.terms) {
    l.args.push_back(t.kind == Term::Kind::Variable
                         ? wf.variables[t.id].name + "@" + std::to_string(t.id)
                         : m.constants.name(make_id<ConstId>(t.id)));
  }
  return {l};
}

/// A random formula over a, b, c, d, equality, ^ v => <=> ! EXIST FORALL.
Formula random_formula(std::mt19937& rng, int depth, std::vector<std::uint32_t>& scope) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  auto term = [&]() {
    int k = pick(static_cast<int>(scope.size()) + 1);
    if (k == static_cast<int>(scope.size())) {
      return Term::constant(make_id<ConstId>(static_cast<std::uint32_t>(pick(2))));
    }
    return Term::var(scope[static_cast<std::size_t>(k)]);
  };
  if (depth == 0 || pick(4) == 0) {
    int p = pick(5);
    if (p == 4) {
      Formula e;
      e.op = Op::Equal;
      e.terms = {term(), term()};
      return e;
    }
    if (p == 3) return atom(3, {term(), term()});
    return atom(static_cast<std::uint32_t>(p), {term()});
  }
  switch (pick(7)) {
    case 0:
      return node(Op::Not, {random_formula(rng, depth - 1, scope)});
    case 1:
      return node(Op::And,
                  {random_formula(rng, depth - 1, scope), random_formula(rng, depth - 1, scope)});
    case 2:
      return node(Op::Or,
                  {random_formula(rng, depth - 1, scope), random_formula(rng, depth - 1, scope)});
    case 3:
      return node(Op::Implies,
                  {random_formula(rng, depth - 1, scope), random_formula(rng, depth - 1, scope)});
    case 4:
      return node(Op::Iff,
                  {random_formula(rng, depth - 1, scope), random_formula(rng, depth - 1, scope)});
    default: {
      // A quantifier over z (variable 2) when it is not already in scope.
      if (std::find(scope.begin(), scope.end(), 2u) != scope.end()) {
        return node(Op::And,
                    {random_formula(rng, depth - 1, scope), random_formula(rng, depth - 1, scope)});
      }
      scope.push_back(2);
      Formula body = random_formula(rng, depth - 1, scope);
      scope.pop_back();
      return quant(pick(2) == 0 ? Op::Exists : Op::Forall, 2, std::move(body));
    }
  }
}

TEST(AlchemyCnf, RandomFormulasMatchTheReferenceOnEveryWorld) {
  Fixture fx;
  std::mt19937 rng(19);
  int with_quantifier = 0, folded = 0;
  for (int n = 0; n < 200; ++n) {
    std::vector<std::uint32_t> scope{0, 1};
    Formula f = random_formula(rng, 3, scope);
    const double w = 1.0 + static_cast<double>(n % 5);
    Model m = fx.split(f, w);
    Reference ref;
    auto expected = ref.clauses(from_formula(fx, f), w);
    std::vector<std::pair<Cl, double>> got;
    for (const WeightedFormula& wf : m.formulas) {
      got.emplace_back(to_cl(m, wf, wf.formula), wf.weight);
      if (wf.weight < 0) ++folded;
    }
    if (ref.fresh > 0 || m.formulas.size() > 4) ++with_quantifier;
    // Tautologies are dropped by the engine and kept by the reference: they add the same
    // constant to every world, so worlds are compared relative to the all-false world.
    double e0 = 0, g0 = 0;
    for (unsigned world = 0; world < 1024; ++world) {
      double e = 0, g = 0;
      for (auto& [c, cw] : expected) e += clause_score(c, cw, world);
      for (auto& [c, cw] : got) g += clause_score(c, cw, world);
      if (world == 0) {
        e0 = e;
        g0 = g;
      }
      ASSERT_NEAR(g - g0, e - e0, 1e-9) << "formula " << n << " world " << world;
    }
  }
  // The sample exercises the interesting paths.
  EXPECT_GT(with_quantifier, 20);
  EXPECT_GT(folded, 5);
}

}  // namespace
}  // namespace ksmc::engine
