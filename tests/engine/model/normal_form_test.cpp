#include "engine/model/normal_form.hpp"
#include "tests/engine/model/formula_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ksmc::engine {
namespace {

using Op = Formula::Op;

/// A small model: type t = {A, B}, predicates a(t), b(t), c(t), d(t, t); formulas are built by
/// the helpers below over variables x (0) and y (1).
struct Fixture {
  Model model;
  WeightedFormula wf;
  Fixture() : model(test::small_model()) {
    wf.variables = {Variable{"x", make_id<TypeId>(0)}, Variable{"y", make_id<TypeId>(0)}};
  }
};

using test::atom;
using test::node;
Formula neg(Formula f) { return node(Op::Not, {std::move(f)}); }
Formula quant(Op op, std::vector<std::uint32_t> vars, Formula body) {
  Formula f = node(op, {std::move(body)});
  f.bound = std::move(vars);
  return f;
}
Formula equal(Term a, Term b) {
  Formula f;
  f.op = Op::Equal;
  f.terms = {a, b};
  return f;
}

const Formula a = atom(0), b = atom(1), c = atom(2);

std::vector<std::string> printed(const Fixture& fx, const std::vector<Formula>& fs) {
  std::vector<std::string> out;
  for (const Formula& f : fs) out.push_back(print_formula(fx.model, fx.wf, f));
  return out;
}

TEST(NormalForm, ImpliesIsOneClause) {
  Fixture fx;
  auto cnf = to_cnf(node(Op::Implies, {a, b}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"(!a(x) v b(x))"}));
}

TEST(NormalForm, IffIsTwoClauses) {
  Fixture fx;
  auto cnf = to_cnf(node(Op::Iff, {a, b}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"(!a(x) v b(x))", "(a(x) v !b(x))"}));
}

TEST(NormalForm, IffWithConjunctionIsThreeClauses) {
  Fixture fx;
  auto cnf = to_cnf(node(Op::Iff, {a, node(Op::And, {b, c})}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"(!a(x) v b(x))", "(!a(x) v c(x))",
                                                        "(a(x) v !b(x) v !c(x))"}));
}

TEST(NormalForm, ExistIsOpaqueLiteral) {
  Fixture fx;
  // a(x) <=> EXIST y d(x,y): 2 clauses, the quantifier kept whole; negated, it becomes FORALL.
  Formula ex = quant(Op::Exists, {1}, atom(3, {Term::var(0), Term::var(1)}));
  auto cnf = to_cnf(node(Op::Iff, {a, ex}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"(!a(x) v EXIST y (d(x,y)))",
                                                        "(a(x) v FORALL y (!d(x,y)))"}));
}

TEST(NormalForm, NnfPushesNegationThroughQuantifiersAndConnectives) {
  Fixture fx;
  Formula f =
      neg(quant(Op::Forall, {1}, node(Op::Implies, {a, atom(3, {Term::var(0), Term::var(1)})})));
  EXPECT_EQ(print_formula(fx.model, fx.wf, to_nnf(f)), "EXIST y (a(x) ^ !d(x,y))");
  EXPECT_EQ(print_formula(fx.model, fx.wf, to_nnf(neg(neg(a)))), "a(x)");
  EXPECT_EQ(print_formula(fx.model, fx.wf, to_nnf(neg(node(Op::Or, {a, neg(b)})))),
            "(!a(x) ^ b(x))");
}

TEST(NormalForm, TautologiesAndDuplicateLiteralsAreRemoved) {
  Fixture fx;
  EXPECT_TRUE(to_cnf(node(Op::Or, {a, neg(a)})).empty());
  EXPECT_TRUE(to_cnf(node(Op::Implies, {a, a})).empty());
  auto cnf = to_cnf(node(Op::Or, {a, b, a}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"(a(x) v b(x))"}));
}

TEST(NormalForm, ConjunctionIsUnitClauses) {
  Fixture fx;
  auto cnf = to_cnf(node(Op::And, {a, neg(b), equal(Term::var(0), Term::var(1))}));
  EXPECT_EQ(printed(fx, cnf), (std::vector<std::string>{"a(x)", "!b(x)", "(x = y)"}));
}

TEST(NormalForm, DistributionOfDisjunctionOverConjunctions) {
  Fixture fx;
  // (a ^ b) v (c ^ !a): 4 clauses, one of them (a v !a) a tautology -> 3.
  auto cnf = to_cnf(node(Op::Or, {node(Op::And, {a, b}), node(Op::And, {c, neg(a)})}));
  EXPECT_EQ(printed(fx, cnf),
            (std::vector<std::string>{"(a(x) v c(x))", "(b(x) v c(x))", "(b(x) v !a(x))"}));
}

TEST(NormalForm, PrintIsFullyParenthesizedWithConstants) {
  Fixture fx;
  Formula f = node(
      Op::Iff, {atom(0, {Term::constant(make_id<ConstId>(0))}),
                node(Op::Or, {b, neg(equal(Term::var(0), Term::constant(make_id<ConstId>(1))))})});
  EXPECT_EQ(print_formula(fx.model, fx.wf, f), "(a(A) <=> (b(x) v !(x = B)))");
}

TEST(NormalForm, SplitWeightsDividesEquallyAmongClauses) {
  Fixture fx;
  // Alchemy smoking example: 0.8 Smokes(x) <=> Cancer(x) becomes two clauses of 0.4.
  WeightedFormula iff = fx.wf;
  iff.formula = node(Op::Iff, {a, b});
  iff.weight = 0.8;
  iff.source_index = 0;
  WeightedFormula hard = fx.wf;
  hard.formula = node(Op::Implies, {a, node(Op::And, {b, atom(2, {Term::var(1)})})});
  hard.hard = true;
  hard.source_index = 1;
  WeightedFormula taut = fx.wf;
  taut.formula = node(Op::Or, {a, neg(a)});
  taut.weight = 2.0;
  taut.source_index = 2;
  fx.model.formulas = {iff, hard, taut};
  Model split = split_weights_over_clauses(fx.model);
  ASSERT_EQ(split.formulas.size(), 4u);
  EXPECT_DOUBLE_EQ(split.formulas[0].weight, 0.4);
  EXPECT_DOUBLE_EQ(split.formulas[1].weight, 0.4);
  EXPECT_EQ(split.formulas[1].source_index, 0u);
  EXPECT_TRUE(split.formulas[2].hard);
  EXPECT_TRUE(split.formulas[3].hard);
  // The clause !a(x) v b(x) of the hard formula does not use y: it keeps only x.
  EXPECT_EQ(split.formulas[2].variables.size(), 1u);
  EXPECT_EQ(print_formula(split, split.formulas[2]), "(!a(x) v b(x))");
  // !a(x) v c(y) keeps both, renumbered in order.
  EXPECT_EQ(split.formulas[3].variables.size(), 2u);
  EXPECT_EQ(print_formula(split, split.formulas[3]), "(!a(x) v c(y))");
  EXPECT_EQ(split.formulas[3].source_index, 1u);
}

}  // namespace
}  // namespace ksmc::engine
