// build_model on ASTs built in C++: weights, `+`/`*` expansion, ranges, evidence, queries.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/model/builder.hpp"
#include "engine/model/normal_form.hpp"
#include "tests/engine/model/build_helpers.hpp"

namespace ksmc::engine {
namespace {

using namespace ksmc::test;
using E = grammar::ast::Expr::Kind;

using Result = BuildResult;

Result build(const MlnBuilder& m, std::vector<grammar::ast::DbFile> evidence = {},
             BuildOptions options = {}) {
  return build_with(m, evidence, options, grammar::WarningOptions{true, {}, false});  // no warnings
}

MlnBuilder one_pred() {
  MlnBuilder m;
  m.domain("t", {"A", "B"}, at(1, 1)).pred("P", {"t"}, at(2, 1)).pred("Q", {"t"}, at(3, 1));
  return m;
}

double weight_of(const grammar::ast::Expr& e) {
  MlnBuilder m = one_pred();
  m.soft(e, atom("P", {var("x")}, at(4, 1)), at(4, 1));
  auto r = build(m);
  EXPECT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  return r.built ? r.built->model.formulas.at(0).weight : NAN;
}

TEST(BuilderWeights, Expressions) {
  EXPECT_NEAR(weight_of(call("log", {op(E::Div, {num(0.9), num(0.1)})})), std::log(9.0), 1e-12);
  EXPECT_NEAR(weight_of(call("logx", {num(0.5)})), std::log(0.5), 1e-12);
  EXPECT_NEAR(weight_of(call("exp", {num(1)})), std::exp(1.0), 1e-12);
  EXPECT_DOUBLE_EQ(weight_of(op(E::Sub, {op(E::Mul, {num(2), num(3)}), op(E::Neg, {num(1)})})), 7);
  EXPECT_DOUBLE_EQ(weight_of(op(E::Add, {num(0.5), num(0.25)})), 0.75);
}

TEST(BuilderWeights, Errors) {
  MlnBuilder m = one_pred();
  m.soft(op(E::Div, {num(1), op(E::Sub, {num(1), num(1)})}, at(4, 3)),
         atom("P", {var("x")}, at(4, 9)), at(4, 1));
  m.soft(call("log", {num(-2)}, at(5, 1)), atom("P", {var("x")}, at(5, 9)), at(5, 1));
  m.soft(call("sqrt", {num(2)}, at(6, 1)), atom("P", {var("x")}, at(6, 9)), at(6, 1));
  m.soft(call("exp", {num(1), num(2)}, at(7, 1)), atom("P", {var("x")}, at(7, 9)), at(7, 1));
  auto r = build(m);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "4:3: error: division by zero in weight expression",
                         "5:1: error: log of a negative number (-2) in weight expression",
                         "6:1: error: unknown function 'sqrt' in weight expression (known: log, "
                         "logx, exp, domSize)",
                         "7:1: error: 'exp' takes 1 argument but is given 2"}));
}

TEST(BuilderWeights, LogZeroIsHardNegationAndInfinityIsHard) {
  MlnBuilder m = one_pred();
  m.soft(call("logx", {num(0)}), implies(atom("P", {var("x")}), atom("Q", {var("x")})), at(4, 1));
  m.soft(num(INFINITY), atom("Q", {var("x")}), at(5, 1));
  m.unweighted(atom("P", {var("x")}), at(6, 1));
  m.hard(atom("Q", {cst("A")}), at(7, 1));
  BuildOptions opts;
  opts.default_weight = 0.25;
  auto r = build(m, {}, opts);
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  const auto& f = r.built->model.formulas;
  ASSERT_EQ(f.size(), 4u);
  EXPECT_TRUE(f[0].hard);
  EXPECT_EQ(print_formula(r.built->model, f[0]), "!(P(x) => Q(x))");
  EXPECT_TRUE(f[1].hard);
  EXPECT_FALSE(f[2].hard);
  EXPECT_FALSE(f[2].has_weight);
  EXPECT_DOUBLE_EQ(f[2].weight, 0.25);
  EXPECT_TRUE(f[3].hard);
  EXPECT_EQ(f[3].source_index, 3u);
}

TEST(BuilderExpand, PlusMakesOneFormulaPerConstantAfterEvidence) {
  MlnBuilder m = one_pred();
  m.pred("R", {"t", "u"}, at(4, 1));
  // P(+x) => R(x, +y): |t| * |u| copies; u grows from evidence.
  m.soft(1.5, implies(atom("P", {plus_var("x")}), atom("R", {var("x"), plus_var("y")})), at(5, 1));
  auto r = build(m, {db({ev("R", {cst("A"), cst("U1")}), ev("R", {cst("C"), cst("U2")}),
                         ev("R", {cst("A"), cst("U3")}, '-')})});
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  const Model& model = r.built->model;
  EXPECT_EQ(model.type(*model.find_type("t")).domain.size(), 3u);  // A, B, C
  ASSERT_EQ(model.formulas.size(), 9u);
  EXPECT_EQ(model.formulas[0].expansion, "+x=A,+y=U1");
  EXPECT_EQ(model.formulas[1].expansion, "+x=A,+y=U2");
  EXPECT_EQ(model.formulas[8].expansion, "+x=C,+y=U3");
  EXPECT_EQ(print_formula(model, model.formulas[8]), "(P(C) => R(C,U3))");
  for (const auto& f : model.formulas) {
    EXPECT_DOUBLE_EQ(f.weight, 1.5);
    EXPECT_EQ(f.source_index, 0u);
    EXPECT_TRUE(f.variables.empty());
  }
}

TEST(BuilderExpand, StarMakesAllSignCombinations) {
  MlnBuilder m = one_pred();
  m.soft(1, implies(star(atom("P", {var("x")})), star(atom("Q", {var("x")}))), at(4, 1));
  m.soft(2, conj({atom("P", {plus_var("x")}), star(atom("Q", {var("x")}))}), at(5, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  const Model& model = r.built->model;
  ASSERT_EQ(model.formulas.size(), 8u);  // 4 + 2 signs * 2 constants
  EXPECT_EQ(model.formulas[0].expansion, "*signs=++");
  EXPECT_EQ(print_formula(model, model.formulas[0]), "(P(x) => Q(x))");
  EXPECT_EQ(model.formulas[1].expansion, "*signs=+-");
  EXPECT_EQ(print_formula(model, model.formulas[1]), "(P(x) => !Q(x))");
  EXPECT_EQ(print_formula(model, model.formulas[3]), "(!P(x) => !Q(x))");
  EXPECT_EQ(model.formulas[7].expansion, "*signs=- +x=B");
  EXPECT_EQ(print_formula(model, model.formulas[7]), "(P(B) ^ !Q(B))");
}

TEST(BuilderExpand, PlusOverAnEmptyDomainWarns) {
  MlnBuilder m = one_pred();
  m.pred("R", {"t", "u"}, at(4, 1));
  m.soft(1, atom("R", {var("x"), plus_var("y")}), at(5, 1));
  grammar::Diagnostics diags(grammar::WarningOptions{false, {"unused-predicate"}, false});
  auto built = build_model(m.file, {}, diags);
  ASSERT_TRUE(built);
  EXPECT_TRUE(built->model.formulas.empty());
  EXPECT_EQ(lines_of(diags), (std::vector<std::string>{
                                 "5:1: warning: '+y' ranges over the empty domain of type 'u': "
                                 "the formula has no copies"}));
}

TEST(BuilderDomains, RangesAndClosedDomains) {
  MlnBuilder m;
  m.range("n", 1, 20, at(1, 1)).pred("V", {"n"}, at(2, 1));
  m.soft(1, atom("V", {cst("21", at(3, 3))}, at(3, 1)), at(3, 1));
  auto open = build(m);
  ASSERT_TRUE(open.built);
  EXPECT_EQ(open.built->model.types[0].domain.size(), 21u);
  EXPECT_EQ(open.built->model.constants.name(open.built->model.types[0].domain[0]), "1");
  BuildOptions closed;
  closed.extend_declared_domains = false;
  auto r = build(m, {db({ev("V", {cst("0", at(1, 3))})})}, closed);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags,
            (std::vector<std::string>{"1:3: error: constant '0' is not in the domain of type 'n'",
                                      "  1:1: note: domain of 'n' declared here",
                                      "3:3: error: constant '21' is not in the domain of type 'n'",
                                      "  1:1: note: domain of 'n' declared here"}));
}

TEST(BuilderEvidence, Errors) {
  MlnBuilder m = one_pred();
  m.soft(1, implies(atom("P", {var("x")}), atom("Q", {var("x")})), at(4, 1));
  auto r = build(m, {db({
                        ev("R", {cst("A")}, '+', at(1, 1)),
                        ev("P", {cst("A"), cst("B")}, '+', at(2, 1)),
                        ev("P", {var("anna", at(3, 3))}, '+', at(3, 1)),
                        ev("P", {cst("bob", at(3, 13))}, '+', at(3, 11)),
                        ev("Q", {cst("A")}, '+', at(4, 1)),
                        ev("Q", {cst("A")}, '-', at(5, 1)),
                        ev("Q", {cst("B")}, '+', at(6, 1), 1.5),
                    })});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "1:1: error: evidence for undeclared predicate 'R'",
                         "2:1: error: evidence: predicate 'P' takes 1 argument but is given 2",
                         "  2:1: note: 'P(t)' is declared here",
                         "3:3: error: 'anna' in evidence starts with a lower-case letter, so it "
                         "is a variable; evidence needs constants (upper-case, a digit, or "
                         "\"quoted\")",
                         "3:13: error: 'bob' in evidence starts with a lower-case letter, so it "
                         "is a variable; evidence needs constants (upper-case, a digit, or "
                         "\"quoted\")",
                         "5:1: error: atom Q(A) is given as false and as true",
                         "  4:1: note: given as true here",
                         "6:1: error: soft evidence probability 1.5 is not in [0, 1]"}));
}

TEST(BuilderEvidence, SoftEvidenceAndDomainsAndSeveralDatabases) {
  MlnBuilder m = one_pred();
  m.soft(1, implies(atom("P", {var("x")}), atom("Q", {var("x")})), at(4, 1));
  grammar::ast::DbFile file =
      db({ev("P", {cst("A")}, '+', {}, 0.7), ev("Q", {cst("B")}, '+', {}, 1.0),
          ev("Q", {cst("A")}, '+', {}, 0.0), ev("P", {cst("B")}, '?')});
  file.databases.emplace_back();
  grammar::ast::DomainDecl d;
  d.type = "t";
  d.constants = {cst("Z")};
  file.databases.back().domains.push_back(d);
  file.databases.back().atoms.push_back(ev("P", {cst("A")}));
  auto r = build(m, {file});
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  ASSERT_EQ(r.built->databases.size(), 2u);
  const auto& atoms = r.built->databases[0].atoms;
  ASSERT_EQ(atoms.size(), 4u);
  EXPECT_EQ(atoms[0].truth, EvidenceAtom::Truth::Unknown);
  EXPECT_DOUBLE_EQ(atoms[0].soft_probability.value(), 0.7);
  EXPECT_EQ(atoms[1].truth, EvidenceAtom::Truth::True);
  EXPECT_FALSE(atoms[1].soft_probability);
  EXPECT_EQ(atoms[2].truth, EvidenceAtom::Truth::False);
  EXPECT_EQ(atoms[3].truth, EvidenceAtom::Truth::Unknown);
  EXPECT_TRUE(r.built->databases[0].declared_closed.empty());
  EXPECT_EQ(r.built->model.types[0].domain.size(), 3u);  // A, B, Z
}

TEST(BuilderEvidence, TwoTrueAtomsInOneMutexBlock) {
  MlnBuilder m;
  m.pred("Outcome", {"throw", "face!"}, at(1, 1));
  m.soft(1, atom("Outcome", {var("t"), var("f")}), at(2, 1));
  auto r = build(m, {db({ev("Outcome", {cst("T1"), cst("F1")}, '+', at(1, 1)),
                         ev("Outcome", {cst("T2"), cst("F1")}, '+', at(2, 1)),
                         ev("Outcome", {cst("T1"), cst("F2")}, '-', at(3, 1)),
                         ev("Outcome", {cst("T1"), cst("F3")}, '+', at(4, 1))})});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "4:1: error: Outcome(T1,F3) and Outcome(T1,F1) are both true, but "
                         "'Outcome(throw, face!)' allows one true atom per block",
                         "  1:1: note: Outcome(T1,F1) is given as true here"}));
}

TEST(BuilderQuery, ResolvesAndReportsErrors) {
  MlnBuilder m = one_pred();
  m.pred("R", {"t", "t"}, at(4, 1));
  m.soft(1, implies(atom("P", {var("x")}), atom("R", {var("x"), var("y")})), at(5, 1));
  m.soft(1, atom("Q", {var("x")}), at(6, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built);
  std::vector<grammar::ast::QueryItem> items(2);
  items[0].predicate = "P";
  items[1].predicate = "R";
  items[1].has_args = true;
  items[1].args = {cst("A"), var("y")};
  grammar::Diagnostics diags;
  auto q = resolve_query(r.built->model, items, diags);
  ASSERT_TRUE(q);
  ASSERT_EQ(q->size(), 2u);
  EXPECT_TRUE((*q)[0].args.empty());
  ASSERT_EQ((*q)[1].args.size(), 2u);
  EXPECT_EQ(r.built->model.constants.name(*(*q)[1].args[0]), "A");
  EXPECT_FALSE((*q)[1].args[1]);

  std::vector<grammar::ast::QueryItem> bad(3);
  bad[0].predicate = "S";
  bad[0].loc = at(1, 1);
  bad[1].predicate = "P";
  bad[1].has_args = true;
  bad[1].args = {cst("A"), cst("B")};
  bad[1].loc = at(1, 3);
  bad[2].predicate = "Q";
  bad[2].has_args = true;
  bad[2].args = {cst("Nobody", at(1, 12))};
  bad[2].loc = at(1, 10);
  EXPECT_FALSE(resolve_query(r.built->model, bad, diags));
  EXPECT_EQ(lines_of(diags), (std::vector<std::string>{
                                 "1:1: error: unknown predicate 'S' in query",
                                 "1:3: error: predicate 'P' takes 1 argument but the query "
                                 "gives 2",
                                 "  2:1: note: 'P' is declared here",
                                 "1:12: error: unknown constant 'Nobody' of type 't' in query"}));
}

}  // namespace
}  // namespace ksmc::engine
