// Dialect detection and the statement shapes of Tuffy, LoMRF, RockIt and pracmln
// (grammar/dialect.cpp, grammar/dialect_syntax.cpp; docs/dialects.md).

#include "grammar/dialect.hpp"

#include <gtest/gtest.h>

#include "parse_helpers.hpp"

namespace ksmc::grammar {
namespace {

using testing::decl_at;
using testing::formula_at;
using testing::message_lines;
using testing::parse_mln;

std::optional<Dialect> detected(const std::string& text) {
  auto d = detect_dialect(text);
  if (!d) return std::nullopt;
  return d->dialect;
}

TEST(DialectNames, RoundTrip) {
  for (Dialect d :
       {Dialect::Alchemy, Dialect::Pracmln, Dialect::Tuffy, Dialect::Lomrf, Dialect::Rockit}) {
    EXPECT_EQ(dialect_from_name(dialect_name(d)), d);
  }
  EXPECT_FALSE(dialect_from_name("prolog"));
}

TEST(DetectDialect, ByConstruct) {
  EXPECT_FALSE(detected("Smokes(person)\n1 Smokes(x) => Cancer(x)\n"));
  EXPECT_EQ(detected("*Friends(person, person)\nSmokes(person)\n"), Dialect::Tuffy);
  EXPECT_EQ(detected("* prop(Prop)\n|c| !p(c) v q(c) <= 1\n"), Dialect::Rockit);
  EXPECT_EQ(detected("red(x)\nconf: !redConf(x,conf) v red(x)\n"), Dialect::Rockit);
  EXPECT_EQ(detected("*p(t, float_)\nq(t)\n"), Dialect::Rockit);
  // RockIt's numeric extension, before Tuffy's `*` declarations.
  EXPECT_EQ(detected("*val(int_)\nsum(int_)\n!val(x) v sum([x+1]).\n"), Dialect::Rockit);
  EXPECT_EQ(detected("lt(x, y) := [x < y]\n"), Dialect::Rockit);
  EXPECT_EQ(detected("InitiatedAt(f, t) => HoldsAt(f, t++).\n"), Dialect::Lomrf);
  EXPECT_EQ(detected("2 H(x) :- B(x)\n"), Dialect::Lomrf);
  EXPECT_EQ(detected("0 shape(?c, +?s) ^ object(?c, +?o)\n"), Dialect::Pracmln);
  EXPECT_EQ(detected("#unique{+?a,+?b}\n"), Dialect::Pracmln);
  EXPECT_FALSE(detected("logx(0.5) p(x) ^ q(x) v r(x)\n"));  // read in Alchemy files too
  EXPECT_EQ(detected("P(smokes(x)) = 0.3\n"), Dialect::Pracmln);
  // Comments and declarations' `?` markers do not count.
  EXPECT_FALSE(detected("// t++ and :- and *p(x)\np(t, s?)\n"));
}

TEST(DetectDialect, ReportsTheConstruct) {
  auto d = detect_dialect("Smokes(person)\n\n*Friends(person, person)\n");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->offset, 16u);
  EXPECT_NE(d->construct.find("closed-world"), std::string::npos);
}

TEST(RockitSyntax, WeightVariable) {
  auto r =
      parse_mln("*redConf(x, float_)\nred(x)\nconf: !redConf(x,conf) v red(x)\n", Dialect::Rockit);
  EXPECT_EQ(r.rendered, "");
  EXPECT_EQ(decl_at(r).weight_variable, "conf");
  EXPECT_TRUE(decl_at(r).has_weight);
  EXPECT_EQ(print_formula(formula_at(r)), "(!redConf(x, conf) v red(x))");
  auto a = parse_mln("red(x)\nconf: !redConf(x,conf) v red(x)\n");
  EXPECT_EQ(message_lines(a.rendered),
            "test.mln:2:1: error: weight variables ('conf:' weights of RockIt/Tuffy) need "
            "--dialect rockit or tuffy\n");
}

TEST(RockitSyntax, NumericPredicateAndArithmeticTerm) {
  auto r = parse_mln(
      "sum(x, y, z) := [x + y == z]\nlt(a, b) := a < b\n*v(int_)\nq(int_, int_)\n"
      "!v(x) v q(x, [x+1]).\n",
      Dialect::Rockit);
  EXPECT_EQ(r.rendered, "");
  ASSERT_EQ(r.file.statements.size(), 5u);
  const ast::PredicateDecl& sum = r.file.statements[0].predicate;
  EXPECT_EQ(sum.name, "sum");
  EXPECT_EQ(sum.definition, "x + y == z");
  EXPECT_EQ(sum.definition_loc.col, 18u);
  EXPECT_EQ(r.file.statements[1].predicate.definition, "a < b");  // the unbracketed form
  const ast::Term& t = formula_at(r).children[1].args[1];
  EXPECT_EQ(t.kind, ast::Term::Kind::Function);
  EXPECT_EQ(t.expression, "x+1");
  // Printed and read back.
  EXPECT_NE(print_mln(r.file).find("sum(x, y, z) := [x + y == z]"), std::string::npos);
  EXPECT_NE(print_mln(r.file).find("q(x, [x+1])"), std::string::npos);
  auto again = parse_mln(print_mln(r.file), Dialect::Rockit);
  EXPECT_EQ(again.rendered, "");
  EXPECT_TRUE(again.file == r.file);
  // Elsewhere: an error naming the dialect.
  auto a = parse_mln("lt(x, y) := [x < y]\nq(t)\nq([t+1])\n");
  EXPECT_EQ(message_lines(a.rendered),
            "test.mln:1:10: error: numeric predicate definitions (':=', RockIt) need --dialect "
            "rockit\n"
            "test.mln:3:3: error: arithmetic terms ('[x+1]', RockIt) need --dialect rockit\n");
}

TEST(RockitSyntax, NumericPredicateErrors) {
  auto r = parse_mln(
      "s(x, y) := [x + y]\nlt(x, y) := [x < z]\ngt(x, y) := [x > y\n"
      "e(x!, y) := [x == y]\nb(x) := [foo(x) > 1]\nc(x, x) := [x > 1]\n"
      ":= [1 > 0]\nq(t)\nq([t+1\n",
      Dialect::Rockit);
  EXPECT_EQ(message_lines(r.rendered),
            "test.mln:1:13: error: the expression of a numeric predicate must be a comparison or "
            "a Boolean combination of comparisons ('==', '<', '&&', NOT(...), ...)\n"
            "test.mln:2:14: error: 'z' in the expression is not an argument of 'lt'\n"
            "test.mln:3:13: error: expected ']' to close the expression at the end of the line\n"
            "test.mln:4:1: error: no '!' or '?' in a numeric predicate's arguments\n"
            "test.mln:5:10: error: unknown function 'foo'\n"
            "test.mln:6:1: error: 'x' names two arguments of 'c'\n"
            "test.mln:7:1: error: expected 'name(x, y, ...)' before ':=' (a numeric predicate "
            "and the variables of its expression)\n"
            "test.mln:9:3: error: unterminated arithmetic term: missing ']'\n");
}

TEST(RockitSyntax, CardinalityAtMostOne) {
  auto r = parse_mln("|c2| !class1(c1) v !class2(c2) v cmap(c1, c2) <= 1\n", Dialect::Rockit);
  EXPECT_EQ(r.rendered, "");
  EXPECT_TRUE(decl_at(r).hard);
  EXPECT_EQ(print_formula(formula_at(r)),
            "(!((class1(c1) ^ class2(c2) ^ cmap(c1, c2)) ^ (class1(c1) ^ class2(c2_2) ^ "
            "cmap(c1, c2_2))) v c2 = c2_2)");
  auto zero = parse_mln("|x| !p(x) v q(x) <= 0\n", Dialect::Rockit);
  EXPECT_EQ(print_formula(formula_at(zero)), "!(p(x) ^ q(x))");
  auto two = parse_mln("|x| !p(x) v q(x) <= 2\n", Dialect::Rockit);
  EXPECT_NE(two.rendered.find("other than '<= 0' and '<= 1' are not supported yet"),
            std::string::npos);
}

TEST(LomrfSyntax, DefiniteClausesAndCompletion) {
  auto r = parse_mln(
      "H(f, t)\nA(f, t)\nB(f, t)\nC(f, z)\n"
      "1.5 H(f, t) :- A(f, t) ^ !B(f, t)\n"
      "H(g, s) :- C(g, z).\n",
      Dialect::Lomrf);
  EXPECT_EQ(r.rendered, "");
  ASSERT_EQ(r.file.statements.size(), 7u);
  EXPECT_EQ(print_formula(formula_at(r, 0)), "((A(f, t) ^ !B(f, t)) => H(f, t))");
  EXPECT_FALSE(decl_at(r, 0).hard);
  EXPECT_EQ(print_expr(decl_at(r, 0).weight), "1.5");
  EXPECT_EQ(print_formula(formula_at(r, 1)), "((EXIST z C(g, z)) => H(g, s))");
  EXPECT_TRUE(decl_at(r, 1).hard);
  // The completion: one hard formula for the head shape H(#0, #1), in the first head's names.
  EXPECT_TRUE(decl_at(r, 2).hard);
  EXPECT_EQ(print_formula(formula_at(r, 2)),
            "(H(f, t) => ((A(f, t) ^ !B(f, t)) v (EXIST z C(f, z))))");
}

TEST(LomrfSyntax, SuccessorTerms) {
  auto r = parse_mln("InitiatedAt(f, t) => HoldsAt(f, t++).\n!HoldsAt(f, t--).\n", Dialect::Lomrf);
  EXPECT_EQ(r.rendered, "");
  const ast::Term& t = formula_at(r).children[1].args[1];
  EXPECT_EQ(t.kind, ast::Term::Kind::Function);
  EXPECT_EQ(t.name, "++");
  EXPECT_EQ(print_formula(formula_at(r, 1)), "!HoldsAt(f, t--)");
  auto a = parse_mln("p(t) => p(t++).\n");
  EXPECT_NE(a.rendered.find("need --dialect lomrf"), std::string::npos);
  auto bad = parse_mln("H(x) v G(x) :- B(x)\n", Dialect::Lomrf);
  EXPECT_NE(bad.rendered.find("the head of a definite clause must be one positive atom"),
            std::string::npos);
}

TEST(PracmlnSyntax, PracGrammarConstantsUniqueAndFixweight) {
  auto r = parse_mln(
      "shape(cluster, shape)\nobject(cluster, object!)\n"
      "#fixweight\n1 shape(?c, box) ^ object(?c, Fork)\n"
      "#unique{+?t1,+?t2}\n0 object(?c1, +?t1) ^ object(?c2, +?t2) ^ ?c1 =/= ?c2\n",
      Dialect::Pracmln);
  EXPECT_EQ(r.rendered, "");
  const ast::Formula& f = formula_at(r);
  EXPECT_EQ(f.children[0].args[1].kind, ast::Term::Kind::Constant);  // box
  EXPECT_EQ(f.children[0].args[0].kind, ast::Term::Kind::Variable);  // ?c
  EXPECT_TRUE(decl_at(r).fixed);
  EXPECT_FALSE(decl_at(r, 1).fixed);
  EXPECT_EQ(decl_at(r, 1).unique_variables, (std::vector<std::string>{"t1", "t2"}));
  auto a = parse_mln("#unique{+?t1,+?t2}\n");
  EXPECT_NE(a.rendered.find("needs --dialect pracmln"), std::string::npos);
}

TEST(ProbcogSyntax, ProbabilityConstraint) {
  auto r =
      parse_mln("attr(object)\n0 attr(x)\nP(attr(x)) = 0.4\nP(!attr(A))=.25\n", Dialect::Pracmln);
  EXPECT_EQ(r.rendered, "");
  const ast::FormulaDecl& c = decl_at(r, 1);
  EXPECT_TRUE(c.probability_constraint);
  EXPECT_FALSE(c.has_weight);
  EXPECT_DOUBLE_EQ(c.probability, 0.4);
  EXPECT_EQ(c.formula, decl_at(r).formula);  // the constraint names the formula `attr(x)`
  EXPECT_EQ(print_mln(r.file), "attr(object)\n0 attr(x)\nP(attr(x)) = 0.4\nP(!attr(A)) = 0.25\n");
  auto again = parse_mln(print_mln(r.file), Dialect::Pracmln);
  EXPECT_EQ(again.rendered, "");
  EXPECT_EQ(again.file, r.file);
  auto alchemy = parse_mln("attr(object)\n0 attr(x)\nP(attr(x)) = 0.4\n");
  EXPECT_NE(alchemy.rendered.find("need --dialect pracmln"), std::string::npos);
  auto range = parse_mln("attr(object)\nP(attr(x)) = 1.5\n", Dialect::Pracmln);
  EXPECT_NE(range.rendered.find("probability 1.5 is not in [0, 1]"), std::string::npos);
  auto weighted = parse_mln("attr(object)\nP(2 attr(x)) = 0.5\n", Dialect::Pracmln);
  EXPECT_NE(weighted.rendered.find("takes no weight"), std::string::npos);
}

TEST(ProbcogSyntax, DomSizeAndPythonInfinity) {
  auto r =
      parse_mln("p(t)\n1 + 2 * domSize(t) p(x)\n-float('inf') p(x) ^ p(y)\nfloat(\"inf\") p(x)\n",
                Dialect::Pracmln);
  EXPECT_EQ(r.rendered, "");
  const ast::Expr& w = decl_at(r).weight;
  ASSERT_EQ(w.args.size(), 2u);
  const ast::Expr& d = w.args[1].args[1];
  EXPECT_EQ(d.function, "domSize");
  EXPECT_EQ(d.type_name, "t");
  EXPECT_EQ(print_expr(w), "(1 + (2 * domSize(t)))");
  EXPECT_EQ(decl_at(r, 1).weight.kind, ast::Expr::Kind::Neg);
  EXPECT_EQ(print_expr(decl_at(r, 2).weight), "(inf)");
  auto again = parse_mln(print_mln(r.file), Dialect::Pracmln);
  EXPECT_EQ(again.rendered, "");
  EXPECT_EQ(print_mln(again.file), print_mln(r.file));
  EXPECT_EQ(again.file, r.file);
  auto other = parse_mln("p(t)\nfloat(2) p(x)\n", Dialect::Pracmln);
  EXPECT_NE(other.rendered.find("only float('inf') and float('-inf') are read"), std::string::npos);
}

}  // namespace
}  // namespace ksmc::grammar
