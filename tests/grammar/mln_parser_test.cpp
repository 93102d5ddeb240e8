// Every construct of the .mln grammar, precedence in both dialects, declarations vs formulas,
// weights and includes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/grammar/parse_helpers.hpp"

namespace ksmc::grammar {
namespace {

using testing::decl_at;
using testing::formula_at;
using testing::message_lines;
using testing::parse_mln;
using K = ast::Formula::Kind;

/// Parses one formula line (after declaring p..s) and prints it fully parenthesized.
std::string printed(const std::string& formula, Dialect d = Dialect::Alchemy) {
  auto r = parse_mln("p(t)\nq(t)\nr(t)\ns(t)\n" + formula + "\n", d);
  EXPECT_FALSE(r.diags.has_errors()) << r.rendered;
  return print_formula(formula_at(r));
}

TEST(MlnParser, DeclarationsAndDomains) {
  auto r = parse_mln(
      "person = {Anna, Bob}\nt = {1,...,20}\nu = {1, ..., 3}\nsmokes(person)\n"
      "friends(person, person)\noutcome(throw, face!)\np(a, b?)\n*cw(person)\n"
      "person motherOf(person)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  const auto& st = r.file.statements;
  ASSERT_EQ(st.size(), 9u);
  EXPECT_EQ(st[0].kind, ast::Statement::Kind::Domain);
  EXPECT_EQ(st[0].domain.type, "person");
  ASSERT_EQ(st[0].domain.constants.size(), 2u);
  EXPECT_EQ(st[0].domain.constants[1].name, "Bob");
  EXPECT_EQ(st[0].domain.constants[1].kind, ast::Term::Kind::Constant);
  EXPECT_TRUE(st[1].domain.is_range);
  EXPECT_EQ(st[1].domain.range_begin, 1);
  EXPECT_EQ(st[1].domain.range_end, 20);
  EXPECT_TRUE(st[2].domain.is_range);
  EXPECT_EQ(st[2].domain.range_end, 3);
  EXPECT_EQ(st[3].kind, ast::Statement::Kind::Predicate);
  EXPECT_EQ(st[3].predicate.name, "smokes");
  EXPECT_EQ(st[4].predicate.args.size(), 2u);
  EXPECT_EQ(st[5].predicate.args[1].marker, ast::ArgDecl::Marker::ExactlyOne);
  EXPECT_EQ(st[5].predicate.args[0].marker, ast::ArgDecl::Marker::None);
  EXPECT_EQ(st[6].predicate.args[1].marker, ast::ArgDecl::Marker::AtMostOne);
  EXPECT_TRUE(st[7].predicate.closed_world);
  EXPECT_EQ(st[8].kind, ast::Statement::Kind::Function);
  EXPECT_EQ(st[8].function.return_type, "person");
  EXPECT_EQ(st[8].function.name, "motherOf");
  EXPECT_EQ(st[8].function.arg_types, std::vector<std::string>{"person"});
  EXPECT_EQ(st[3].predicate.loc, (SourceLoc{0, 4, 1}));
}

TEST(MlnParser, DeclarationRuleBareAtomAfterDeclarationIsFormula) {
  auto r = parse_mln("Smokes(person)\nSmokes(x)\nSmokes(Anna)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  ASSERT_EQ(r.file.statements.size(), 3u);
  EXPECT_EQ(r.file.statements[0].kind, ast::Statement::Kind::Predicate);
  EXPECT_EQ(r.file.statements[1].kind, ast::Statement::Kind::Formula);
  EXPECT_FALSE(r.file.statements[1].formula.has_weight);
  EXPECT_EQ(r.file.statements[1].formula.formula.args[0].kind, ast::Term::Kind::Variable);
  EXPECT_EQ(r.file.statements[2].formula.formula.args[0].kind, ast::Term::Kind::Constant);
}

TEST(MlnParser, DeclarationRuleNotForWeightedHardOrConnectedLines) {
  // None of these is declaration-shaped although the predicates are new.
  auto r = parse_mln("1 a(x)\nb(x).\nc(x) ^ d(x)\ne(X, 0)\nf(\"q\")\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  for (const auto& s : r.file.statements) EXPECT_EQ(s.kind, ast::Statement::Kind::Formula);
  EXPECT_TRUE(r.file.statements[0].formula.has_weight);
  EXPECT_TRUE(r.file.statements[1].formula.hard);
}

TEST(MlnParser, TermsVariablesConstants) {
  auto r = parse_mln("p(t,t,t,t)\np(x, Anna, 42, \"a b\")\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  const auto& f = formula_at(r);
  ASSERT_EQ(f.args.size(), 4u);
  EXPECT_EQ(f.args[0].kind, ast::Term::Kind::Variable);
  EXPECT_EQ(f.args[1].kind, ast::Term::Kind::Constant);
  EXPECT_EQ(f.args[2].kind, ast::Term::Kind::Constant);
  EXPECT_EQ(f.args[2].name, "42");
  EXPECT_TRUE(f.args[3].quoted);
  EXPECT_EQ(f.args[3].name, "a b");
  EXPECT_EQ(f.args[1].loc, (SourceLoc{0, 2, 6}));
}

TEST(MlnParser, Connectives) {
  EXPECT_EQ(printed("!p(x)"), "!p(x)");
  EXPECT_EQ(printed("p(x) ^ q(x) ^ r(x)"), "(p(x) ^ q(x) ^ r(x))");
  EXPECT_EQ(printed("p(x) v q(x) v r(x)"), "(p(x) v q(x) v r(x))");
  EXPECT_EQ(printed("p(x) => q(x)"), "(p(x) => q(x))");
  EXPECT_EQ(printed("p(x) <=> q(x)"), "(p(x) <=> q(x))");
  EXPECT_EQ(printed("!(p(x) ^ q(x))"), "!(p(x) ^ q(x))");
  EXPECT_EQ(printed("(p(x))"), "p(x)");
}

TEST(MlnParser, PrecedenceOfImplicationAndEquivalence) {
  // ! > ^/v > => > <=>; => right-associative; <=> left-associative.
  EXPECT_EQ(printed("p(x) => q(x) => r(x)"), "(p(x) => (q(x) => r(x)))");
  EXPECT_EQ(printed("p(x) <=> q(x) <=> r(x)"), "((p(x) <=> q(x)) <=> r(x))");
  EXPECT_EQ(printed("p(x) ^ q(x) => r(x) v s(x)"), "((p(x) ^ q(x)) => (r(x) v s(x)))");
  EXPECT_EQ(printed("p(x) => q(x) <=> r(x)"), "((p(x) => q(x)) <=> r(x))");
  EXPECT_EQ(printed("!p(x) ^ q(x)"), "(!p(x) ^ q(x))");
  EXPECT_EQ(printed("p(x) => q(x) <=> r(x)", Dialect::Pracmln), "((p(x) => q(x)) <=> r(x))");
}

TEST(MlnParser, AndOrPrecedenceDiffersByDialect) {
  const std::string text = "p(t)\nq(t)\nr(t)\n  p(x) ^ q(x) v r(x)\n";
  auto a = parse_mln(text, Dialect::Alchemy);
  auto p = parse_mln(text, Dialect::Pracmln);
  EXPECT_EQ(print_formula(formula_at(a)), "((p(x) ^ q(x)) v r(x))");
  EXPECT_EQ(print_formula(formula_at(p)), "(p(x) ^ (q(x) v r(x)))");
  EXPECT_EQ(formula_at(a).kind, K::Or);
  EXPECT_EQ(formula_at(p).kind, K::And);
  const std::string warning =
      "test.mln:4:3: warning: '^' and 'v' are mixed without parentheses; Alchemy reads "
      "'a ^ b v c' as '(a ^ b) v c' but pracmln as 'a ^ (b v c)'; read here as ";
  EXPECT_EQ(message_lines(a.rendered),
            warning + "Alchemy does (add parentheses to make it clear) [-Wmixed-and-or]\n");
  EXPECT_EQ(message_lines(p.rendered),
            warning + "pracmln does (add parentheses to make it clear) [-Wmixed-and-or]\n");
  EXPECT_EQ(a.diags.warning_count(), 1u);
  EXPECT_FALSE(a.diags.has_errors());
  // Longer mixes group the same way.
  EXPECT_EQ(printed("p(x) v q(x) ^ r(x) v s(x)"), "(p(x) v (q(x) ^ r(x)) v s(x))");
  EXPECT_EQ(printed("p(x) v q(x) ^ r(x) v s(x)", Dialect::Pracmln),
            "((p(x) v q(x)) ^ (r(x) v s(x)))");
}

TEST(MlnParser, NoMixedWarningWithParentheses) {
  auto r = parse_mln("p(t)\nq(t)\nr(t)\n(p(x) ^ q(x)) v r(x)\np(x) ^ (q(x) v r(x))\n");
  EXPECT_EQ(r.diags.warning_count(), 0u) << r.rendered;
  WarningOptions off;
  off.disabled.insert("mixed-and-or");
  SourceManager sm;
  Diagnostics d(off);
  parse_mln_text("x.mln", "p(t)\nq(t)\nr(t)\np(x) ^ q(x) v r(x)\n", sm, d);
  EXPECT_EQ(d.warning_count(), 0u);
}

TEST(MlnParser, QuantifiersAndEquality) {
  EXPECT_EQ(printed("EXIST x,y (p(x) ^ q(y))"), "(EXIST x, y (p(x) ^ q(y)))");
  EXPECT_EQ(printed("FORALL x p(x)"), "(FORALL x p(x))");
  EXPECT_EQ(printed("Exist x p(x)"), "(EXIST x p(x))");
  EXPECT_EQ(printed("exist x p(x)"), "(EXIST x p(x))");
  EXPECT_EQ(printed("Forall x p(x)"), "(FORALL x p(x))");
  EXPECT_EQ(printed("forall x p(x)"), "(FORALL x p(x))");
  EXPECT_EQ(printed("FORALL s EXIST t p(s) ^ q(t)"), "(FORALL s (EXIST t (p(s) ^ q(t))))");
  EXPECT_EQ(printed("p(x) => EXIST y (q(y))"), "(p(x) => (EXIST y q(y)))");
  EXPECT_EQ(printed("x = y"), "x = y");
  EXPECT_EQ(printed("!(x = y)"), "!(x = y)");
  EXPECT_EQ(printed("x != y"), "x != y");
  EXPECT_EQ(printed("x =/= y"), "x != y");
  EXPECT_EQ(printed("p(x) ^ x = Anna => q(x)"), "((p(x) ^ x = Anna) => q(x))");
  auto r = parse_mln("p(t)\nEXIST x p(x)\n");
  EXPECT_EQ(formula_at(r).kind, K::Exists);
  EXPECT_EQ(formula_at(r).variables.at(0).name, "x");
}

TEST(MlnParser, AlchemyPlusStarAndPracmlnMarkers) {
  auto r = parse_mln("p(t,t)\nq(t)\np(x, +y) => *q(x)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  const auto& f = formula_at(r);
  EXPECT_TRUE(f.children[0].args[1].plus);
  EXPECT_TRUE(f.children[1].star);
  // `?x` is pracmln's (PRAC grammar); in the Alchemy dialect it is an error naming pracmln.
  auto prac = parse_mln("p(t,t)\n0 p(?c, +?s)\n", Dialect::Pracmln);
  ASSERT_FALSE(prac.diags.has_errors()) << prac.rendered;
  EXPECT_NE(parse_mln("p(t,t)\n0 p(?c, +?s)\n").rendered.find("needs --dialect pracmln"),
            std::string::npos);
  const auto& g = formula_at(prac);
  EXPECT_TRUE(g.args[0].exist_unique);
  EXPECT_EQ(g.args[0].name, "c");
  EXPECT_TRUE(g.args[1].plus);
  EXPECT_TRUE(g.args[1].exist_unique);
  EXPECT_EQ(print_formula(g), "p(?c, +?s)");
}

TEST(MlnParser, Weights) {
  auto r = parse_mln(
      "p(t)\n1.5 p(x)\n-2 p(x)\n1e-1 p(x)\n.5 p(x)\nlog(0.9/0.1) p(x)\nlogx(0.9) p(x)\n"
      "exp(1) + 2 * -3 p(x)\n(1.5) (p(x))\np(x).\n@5 p(x)\np(x)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  EXPECT_DOUBLE_EQ(decl_at(r, 0).weight.value, 1.5);
  EXPECT_EQ(decl_at(r, 0).weight_text, "1.5");
  EXPECT_DOUBLE_EQ(decl_at(r, 1).weight.value, -2);
  EXPECT_DOUBLE_EQ(decl_at(r, 2).weight.value, 0.1);
  EXPECT_DOUBLE_EQ(decl_at(r, 3).weight.value, 0.5);
  EXPECT_EQ(decl_at(r, 4).weight_text, "log(0.9/0.1)");
  EXPECT_EQ(print_expr(decl_at(r, 4).weight), "log((0.9 / 0.1))");
  EXPECT_EQ(decl_at(r, 5).weight.function, "logx");
  EXPECT_EQ(print_expr(decl_at(r, 6).weight), "(exp(1) + (2 * -3))");
  EXPECT_EQ(decl_at(r, 6).weight_text, "exp(1) + 2 * -3");
  EXPECT_EQ(decl_at(r, 7).weight_text, "(1.5)");
  EXPECT_TRUE(decl_at(r, 7).formula.parenthesized);
  EXPECT_TRUE(decl_at(r, 8).hard);
  EXPECT_FALSE(decl_at(r, 8).has_weight);
  EXPECT_TRUE(decl_at(r, 9).fixed);
  EXPECT_DOUBLE_EQ(decl_at(r, 9).weight.value, 5);
  EXPECT_FALSE(decl_at(r, 10).has_weight);
  EXPECT_EQ(decl_at(r, 0).loc, (SourceLoc{0, 2, 1}));
  EXPECT_EQ(decl_at(r, 9).loc, (SourceLoc{0, 11, 1}));
  EXPECT_EQ(decl_at(r, 9).weight.loc, (SourceLoc{0, 11, 2}));
  EXPECT_EQ(decl_at(r, 10).loc, (SourceLoc{0, 12, 1}));
}

TEST(MlnParser, ParenthesizedFormulaIsNotAWeight) {
  auto r = parse_mln("p(t)\nq(t)\n(p(x) ^ q(x)) => p(x)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  EXPECT_FALSE(decl_at(r).has_weight);
  EXPECT_EQ(formula_at(r).kind, K::Implies);
}

TEST(MlnParser, CommentsAndContinuationLines) {
  auto r = parse_mln(
      "// declarations\np(t) /* a\nblock */\nq(t)\n\np(x) ^\n  q(x)\np(x)\n  => q(x)\n"
      "(p(x) v\n q(x))  // trailing\np(\"a//b\")\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  ASSERT_EQ(r.file.statements.size(), 6u);
  EXPECT_EQ(print_formula(formula_at(r, 0)), "(p(x) ^ q(x))");
  EXPECT_EQ(print_formula(formula_at(r, 1)), "(p(x) => q(x))");
  EXPECT_EQ(print_formula(formula_at(r, 2)), "(p(x) v q(x))");
  EXPECT_EQ(formula_at(r, 3).args[0].name, "a//b");
}

TEST(MlnParser, FalseAndTrueArePredicateNames) {
  auto r = parse_mln("false(o)\ntrue(o)\nfalse(x) => !true(x)\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  EXPECT_EQ(print_formula(formula_at(r)), "(false(x) => !true(x))");
}

class IncludeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ksmc_grammar_include_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "sub");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(IncludeTest, StatementsAppearInPlaceWithTheirOwnFile) {
  write("main.mln", "p(t)\n#include \"sub/inc.mln\"\n2 p(x) => q(x)\n");
  write("sub/inc.mln", "q(t)\n#include \"more.mln\"\n");
  write("sub/more.mln", "1 q(x)\n");
  SourceManager sm;
  Diagnostics d;
  auto f = parse_mln_file((dir_ / "main.mln").string(), sm, d);
  ASSERT_TRUE(f);
  ASSERT_FALSE(d.has_errors()) << d.render(sm);
  ASSERT_EQ(f->statements.size(), 4u);
  EXPECT_EQ(f->statements[1].predicate.name, "q");
  EXPECT_EQ(sm.name(f->statements[1].predicate.loc.file), (dir_ / "sub/inc.mln").string());
  EXPECT_EQ(sm.name(f->statements[2].formula.loc.file), (dir_ / "sub/more.mln").string());
  EXPECT_EQ(f->statements[3].formula.loc, (SourceLoc{0, 3, 1}));
}

TEST_F(IncludeTest, MissingFileAndCycle) {
  write("a.mln", "p(t)\n#include \"b.mln\"\n#include \"nope.mln\"\n");
  write("b.mln", "#include \"a.mln\"\nq(t)\n");
  SourceManager sm;
  Diagnostics d;
  auto f = parse_mln_file((dir_ / "a.mln").string(), sm, d);
  ASSERT_TRUE(f);
  const std::string a = (dir_ / "a.mln").string(), b = (dir_ / "b.mln").string();
  EXPECT_EQ(message_lines(d.render(sm)),
            a + ":3:1: error: cannot open included file 'nope.mln' (looked for '" +
                (dir_ / "nope.mln").string() + "')\n" + b + ":1:1: error: include cycle: '" + a +
                "' is already being read\n");
  EXPECT_EQ(f->statements.size(), 2u);
}

TEST_F(IncludeTest, DepthBound) {
  write("a.mln", "#include \"b.mln\"\n");
  write("b.mln", "#include \"c.mln\"\n");
  write("c.mln", "p(t)\n");
  SourceManager sm;
  Diagnostics d;
  ParseOptions options;
  options.max_include_depth = 1;
  auto f = parse_mln_file((dir_ / "a.mln").string(), sm, d, options);
  ASSERT_TRUE(f);
  EXPECT_EQ(message_lines(d.render(sm)),
            (dir_ / "b.mln").string() + ":1:1: error: includes nested deeper than 1 levels\n");
}

TEST(MlnParser, UnreadableFileGivesNullopt) {
  SourceManager sm;
  Diagnostics d;
  EXPECT_FALSE(parse_mln_file("/nonexistent/dir/x.mln", sm, d));
}

}  // namespace
}  // namespace ksmc::grammar
