// Printing is fully parenthesized: parse -> print -> parse gives an equal AST, in both dialects.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/grammar/parse_helpers.hpp"

namespace ksmc::grammar {
namespace {

using testing::parse_mln;

const char* const kDecls = "p(t)\nq(t)\nr(t)\ns(t,t)\nf(t)\n";

const char* const kFormulas[] = {
    "p(x)",
    "!p(x)",
    "!!p(x)",
    "p(x) ^ q(x) ^ r(x)",
    "p(x) v q(x) ^ r(x)",
    "p(x) ^ q(x) v r(x) ^ p(y) v q(y)",
    "p(x) => q(x) => r(x)",
    "p(x) <=> q(x) <=> r(x)",
    "(p(x) ^ q(x)) ^ r(x)",
    "!(p(x) v q(x)) => r(x)",
    "EXIST x,y (s(x,y) ^ p(x))",
    "FORALL x EXIST y s(x,y) v p(x)",
    "p(x) => EXIST y (s(x, y) ^ !(x = y))",
    "x = y v x != Anna",
    "x =/= y",
    "s(x, +y) ^ *p(x)",
    "*p(x) v *q(x)",
    "s(\"quoted const\", 42)",
    "s(motherOf(x), y) => p(x)",
    "motherOf(x) = y",
    "0_0 = x",  // fuzzer finding: a digit-led constant must not re-parse as a weight
    "(8x = 9y)",
    "f(x) ^ !f(y) <=> (p(x) v (q(x) ^ r(y)))",
};

const char* const kWeights[] = {
    "1.5",          "-2", "1e-1", ".5", "log(0.9/0.1)", "logx(0.9)", "exp(2) * 3 - -1",
    "-(1 + 2) / 4", "@5", "(0.5)"};

TEST(Print, FormulaRoundTripBothDialects) {
  for (Dialect d : {Dialect::Alchemy, Dialect::Pracmln}) {
    for (const char* text : kFormulas) {
      auto first = parse_mln(std::string(kDecls) + "1 " + text + "\n", d);
      ASSERT_FALSE(first.diags.has_errors()) << text << "\n" << first.rendered;
      const ast::Formula& f = testing::formula_at(first);
      std::string printed = print_formula(f);
      // The printed form means the same in the other dialect too.
      for (Dialect d2 : {Dialect::Alchemy, Dialect::Pracmln}) {
        auto second = parse_mln(std::string(kDecls) + "1 " + printed + "\n", d2);
        ASSERT_FALSE(second.diags.has_errors()) << printed << "\n" << second.rendered;
        EXPECT_EQ(testing::formula_at(second), f) << text << " -> " << printed;
        EXPECT_EQ(second.diags.warning_count(), 0u) << printed;
      }
    }
  }
}

TEST(Print, PracmlnVariablesRoundTripInPracmln) {
  // `?x` is pracmln's (PRAC grammar: the file's other lower-case names are constants); in
  // another dialect it is an error naming pracmln.
  const std::string text = std::string(kDecls) + "1 s(?c, +?s) ^ p(box)\n";
  auto first = parse_mln(text, Dialect::Pracmln);
  ASSERT_FALSE(first.diags.has_errors()) << first.rendered;
  EXPECT_EQ(testing::formula_at(first).children[1].args[0].kind, ast::Term::Kind::Constant);
  auto second = parse_mln(print_mln(first.file), Dialect::Pracmln);
  ASSERT_FALSE(second.diags.has_errors()) << second.rendered;
  EXPECT_EQ(second.file, first.file);
  auto alchemy = parse_mln(text);
  EXPECT_NE(alchemy.rendered.find("pracmln variable '?c' (PRAC grammar) needs --dialect pracmln"),
            std::string::npos)
      << alchemy.rendered;
}

TEST(Print, WholeFileRoundTrip) {
  std::string text = std::string("person = {Anna, Bob, \"C d\"}\nt = {1,...,5}\n") + kDecls +
                     "o(t, t!)\n*c(t)\nperson motherOf(person)\n";
  for (const char* w : kWeights) text += std::string(w) + " p(x) ^ q(x)\n";
  for (const char* f : kFormulas) text += std::string(f) + ".\n";
  auto first = parse_mln(text);
  ASSERT_FALSE(first.diags.has_errors()) << first.rendered;
  std::string printed = print_mln(first.file);
  auto second = parse_mln(printed);
  ASSERT_FALSE(second.diags.has_errors()) << printed << second.rendered;
  EXPECT_EQ(second.file, first.file) << printed;
  EXPECT_EQ(print_mln(second.file), printed);
}

TEST(Print, ExactText) {
  auto r = parse_mln(std::string(kDecls) + "@1.5 p(x) ^ q(x) v !r(x) => EXIST y s(x,y).\n");
  ASSERT_FALSE(r.diags.has_errors()) << r.rendered;
  EXPECT_EQ(print_mln(r.file),
            "p(t)\nq(t)\nr(t)\ns(t, t)\nf(t)\n"
            "@1.5 (((p(x) ^ q(x)) v !r(x)) => (EXIST y s(x, y))).\n");
}

TEST(Print, DbRoundTrip) {
  const std::string text =
      "person = {Ann, Bob}\nsmokes(Ann)\n!smokes(Bob)\n?f(Ann, Bob)\n0.25 c(Ann)\n---\n"
      "C = motherOf(A)\np(\"x y\", 3)\n";
  SourceManager sm;
  Diagnostics d;
  auto first = parse_db_text("a.db", text, sm, d);
  ASSERT_TRUE(first);
  std::string printed = print_db(*first);
  EXPECT_EQ(printed,
            "person = {Ann, Bob}\nsmokes(Ann)\n!smokes(Bob)\n?f(Ann, Bob)\n0.25 c(Ann)\n---\n"
            "C = motherOf(A)\np(\"x y\", 3)\n");
  auto second = parse_db_text("b.db", printed, sm, d);
  ASSERT_FALSE(d.has_errors()) << d.render(sm);
  EXPECT_EQ(*second, *first);
}

/// Inputs the fuzzers found (tests/grammar/fuzz_regressions): the fuzzer's round-trip check.
TEST(Print, FuzzRegressions) {
  namespace fs = std::filesystem;
  std::size_t n = 0;
  for (const auto& e :
       fs::directory_iterator(fs::path(KSMC_SOURCE_DIR) / "tests/grammar" / "fuzz_regressions")) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    ++n;
    if (e.path().extension() == ".db") {
      SourceManager sm;
      Diagnostics d;
      auto first = parse_db_text("a.db", text, sm, d);
      if (d.has_errors()) continue;
      Diagnostics d2;
      auto second = parse_db_text("b.db", print_db(*first), sm, d2);
      EXPECT_FALSE(d2.has_errors()) << e.path() << "\n" << d2.render(sm);
      EXPECT_TRUE(*second == *first) << e.path() << " printed as:\n" << print_db(*first);
      continue;
    }
    for (Dialect d : {Dialect::Alchemy, Dialect::Pracmln}) {
      auto first = parse_mln(text, d);
      if (first.diags.has_errors()) continue;
      const std::string printed = print_mln(first.file);
      for (Dialect d2 : {Dialect::Alchemy, Dialect::Pracmln}) {
        auto second = parse_mln(printed, d2);
        EXPECT_FALSE(second.diags.has_errors()) << e.path() << "\n" << second.rendered;
        EXPECT_EQ(second.diags.warning_count(), 0u) << e.path() << "\n" << second.rendered;
        EXPECT_EQ(second.file, first.file) << e.path() << " printed as:\n" << printed;
      }
    }
  }
  EXPECT_GT(n, 0u);
}

TEST(Print, TermsAndExprs) {
  ast::Term t;
  t.name = "x";
  t.plus = true;
  EXPECT_EQ(print_term(t), "+x");
  ast::Expr e;
  e.value = 0.1;
  EXPECT_EQ(print_expr(e), "0.1");
  e.value = -2;
  EXPECT_EQ(print_expr(e), "-2");
}

}  // namespace
}  // namespace ksmc::grammar
