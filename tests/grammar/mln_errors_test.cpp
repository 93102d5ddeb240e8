// Exact error texts with line:col for typical mistakes, the "not supported yet" constructs of
// other systems, and recovery (one run reports every error).

#include <gtest/gtest.h>

#include "tests/grammar/parse_helpers.hpp"

namespace ksmc::grammar {
namespace {

using testing::message_lines;
using testing::parse_mln;

std::string errors_of(const std::string& text, Dialect d = Dialect::Alchemy) {
  return message_lines(parse_mln(text, d).rendered);
}

TEST(MlnErrors, UnterminatedComment) {
  EXPECT_EQ(errors_of("p(t)\n  /* never closed\np(x)\n"),
            "test.mln:2:3: error: unterminated comment: '/*' has no matching '*/'\n");
}

TEST(MlnErrors, MissingCloseParen) {
  EXPECT_EQ(errors_of("p(t)\nq(t)\n1 (p(x) ^ q(x) => p(x)\n"),
            "test.mln:3:23: error: expected ')' to close '(' opened at 3:3\n");
  EXPECT_EQ(errors_of("p(t)\n1 p(x\n"),
            "test.mln:2:6: error: expected ')' to close '(' opened at 2:4\n");
  EXPECT_EQ(errors_of("p(t)\n1 p(x y)\n"),
            "test.mln:2:7: error: expected ')' to close '(' opened at 2:4, found 'y'\n");
}

TEST(MlnErrors, MissingOperand) {
  EXPECT_EQ(errors_of("p(t)\n1 p(x) =>\n"),
            "test.mln:2:10: error: expected a formula after '=>'\n");
  EXPECT_EQ(errors_of("p(t)\n1 p(x) ^ ) \n"),
            "test.mln:2:10: error: expected a formula after '^', found ')'\n");
  EXPECT_EQ(errors_of("p(t)\n1 !\n"), "test.mln:2:4: error: expected a formula after '!'\n");
  EXPECT_EQ(errors_of("p(t)\n1 EXIST x\n"), "test.mln:2:10: error: expected a formula after 'x'\n");
  EXPECT_EQ(errors_of("p(t,t)\n1 p(x,)\n"),
            "test.mln:2:7: error: expected a term after ',', found ')'\n");
}

TEST(MlnErrors, TrailingGarbageAndBadStarts) {
  EXPECT_EQ(errors_of("p(t)\n1 p(x) p(y)\n"),
            "test.mln:2:8: error: unexpected 'p' after the formula; expected '^', 'v', '=>', "
            "'<=>', '.' or the end of the line\n");
  EXPECT_EQ(errors_of("p(t)\n1.5\n"),
            "test.mln:2:4: error: expected a formula after the "
            "weight '1.5'\n");
  EXPECT_EQ(errors_of("p(t)\n1.5 => p(x)\n"),
            "test.mln:2:5: error: expected a formula after the weight '1.5', found '=>'\n");
  EXPECT_EQ(errors_of("p(t)\n) p(x)\n"),
            "test.mln:2:1: error: expected a declaration or a formula, found ')'\n");
  // A bare name is the declaration of a zero-argument predicate.
  EXPECT_EQ(errors_of("Rain\n"), "");
  EXPECT_EQ(errors_of("t = {A, B\n"),
            "test.mln:1:10: error: expected '}' to close '{' opened at 1:5\n");
}

TEST(MlnErrors, BadTokens) {
  EXPECT_EQ(errors_of("p(t)\n1 p(x) % q(x)\n"), "test.mln:2:8: error: unknown character '%'\n");
  EXPECT_EQ(errors_of("p(t)\n1 p(x) & p(y)\n"), "test.mln:2:8: error: unknown character '&'\n");
  EXPECT_EQ(errors_of("p(t)\n1 p(\"abc)\n"),
            "test.mln:2:5: error: unterminated string constant: missing closing '\"'\n");
  EXPECT_EQ(errors_of("#define X\n"),
            "test.mln:1:1: error: unknown directive '#define'; expected '#include \"file\"'\n");
  EXPECT_EQ(errors_of("#include nofile\n"),
            "test.mln:1:10: error: expected a quoted file name after '#include'\n");
}

/// Each construct of another system: the exact "not supported yet" message at its token.
struct Unsupported {
  const char* text;
  const char* expected;
};

class MlnUnsupported : public ::testing::TestWithParam<Unsupported> {};

TEST_P(MlnUnsupported, Message) {
  EXPECT_EQ(errors_of(std::string("p(t)\nq(t,t)\n") + GetParam().text + "\n"), GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    Constructs, MlnUnsupported,
    ::testing::Values(
        Unsupported{"conf: !p(x) v p(y)",
                    "test.mln:3:1: error: weight variables ('conf:' weights of RockIt/Tuffy) need "
                    "--dialect rockit or tuffy\n"},
        Unsupported{"|x| q(x,y) <= 1",
                    "test.mln:3:1: error: cardinality constraints ('|x| ... <= n', RockIt) need "
                    "--dialect rockit\n"},
        Unsupported{"q(x,y) | p(x)",
                    "test.mln:3:8: error: '|' between literals is not supported yet; write 'v' "
                    "for a disjunction\n"},
        Unsupported{"q(x, t) => q(x, t++).",
                    "test.mln:3:18: error: successor terms ('t++', 't--', LoMRF) need --dialect "
                    "lomrf\n"},
        Unsupported{"q(x, t--) => p(x)",
                    "test.mln:3:7: error: successor terms ('t++', 't--', LoMRF) need --dialect "
                    "lomrf\n"},
        Unsupported{"2 q(x,t) :- p(x) ^ p(t)",
                    "test.mln:3:10: error: definite clauses (':-', LoMRF) need --dialect "
                    "lomrf\n"},
        Unsupported{"P(p(A)) = 0.4",
                    "test.mln:3:1: error: probability constraints ('P(F) = p', ProbCog/pracmln) "
                    "need --dialect pracmln\n"},
        Unsupported{"#fuzzy\nr(t)",
                    "test.mln:3:1: error: pracmln '#fuzzy' needs --dialect pracmln\n"},
        Unsupported{"#unique{+?a,+?b}",
                    "test.mln:3:1: error: pracmln '#unique' needs --dialect pracmln\n"},
        Unsupported{"#fixweight",
                    "test.mln:3:1: error: pracmln '#fixweight' needs --dialect pracmln\n"},
        Unsupported{"(z < x) ^ p(z) => p(x)",
                    "test.mln:3:4: error: Alchemy internal predicates and comparisons ('<', '<=', "
                    "'>', '>=') are not supported yet\n"},
        Unsupported{"#include \"functions.cpp\"",
                    "test.mln:3:1: error: linked-in C++ functions and predicates ('#include "
                    "\"functions.cpp\"', Alchemy) are not supported yet\n"},
        Unsupported{"sum(x,y,z) := [x+y == z]",
                    "test.mln:3:12: error: numeric predicate definitions (':=', RockIt) need "
                    "--dialect rockit\n"},
        Unsupported{"$n = 5",
                    "test.mln:3:1: error: weight variables ('$name', ProbCog) are not supported "
                    "yet\n"},
        Unsupported{"count(q(x,y)|x)=6.",
                    "test.mln:3:1: error: count constraints ('count(...) = n', ProbCog) are not "
                    "supported yet\n"},
        Unsupported{"float(2) p(x)",
                    "test.mln:3:1: error: Python expressions in weights ('float(...)', pracmln) "
                    "are not supported yet (only float('inf') and float('-inf') are read)\n"},
        Unsupported{"q(x, y!)",
                    "test.mln:3:7: error: '!' after a formula argument (Alchemy's 'p(x, y!)' "
                    "shorthand) is not supported yet; declare the argument with '!' instead\n"},
        Unsupported{"!p(x) v sum([x+1])",
                    "test.mln:3:13: error: arithmetic terms ('[x+1]', RockIt) need --dialect "
                    "rockit\n"}));

TEST(MlnErrors, RecoveryReportsEveryError) {
  const std::string text =
      "p(t)\n"
      "1 p(x) ^\n"  // continues on the next line ...
      "  )\n"       // ... where the operand is missing
      "2 p(x)\n"    // fine
      "3 p(x) %\n"  // bad character
      "4 (p(x)\n"   // unclosed paren: continuation stops at the blank line
      "\n"
      "5 p(x)\n"  // fine
      "6 q(x) :- p(x)\n";
  auto r = parse_mln(text);
  EXPECT_EQ(message_lines(r.rendered),
            "test.mln:3:3: error: expected a formula after '^', found ')'\n"
            "test.mln:5:8: error: unknown character '%'\n"
            "test.mln:6:8: error: expected ')' to close '(' opened at 6:3\n"
            "test.mln:9:8: error: definite clauses (':-', LoMRF) need --dialect lomrf\n");
  EXPECT_EQ(r.file.statements.size(), 3u);  // p(t), 2 p(x), 5 p(x)
}

TEST(MlnErrors, RenderedWithSnippetAndCaret) {
  auto r = parse_mln("p(t)\n1 p(x) =>\n");
  EXPECT_EQ(r.rendered,
            "test.mln:2:10: error: expected a formula after '=>'\n"
            "  1 p(x) =>\n"
            "           ^\n");
}

TEST(MlnErrors, DeepNestingIsAnErrorNotACrash) {
  // The recursive descent is bounded: 100,000 '(' or '!' give one located error.
  const std::string parens = "p(t)\n1 " + std::string(100000, '(') + "p(x)\n";
  EXPECT_EQ(errors_of(parens),
            "test.mln:2:203: error: nested more than 200 levels deep; not supported\n");
  const std::string nots = "p(t)\n1 " + std::string(100000, '!') + "p(x)\n";
  EXPECT_EQ(errors_of(nots),
            "test.mln:2:203: error: nested more than 200 levels deep; not supported\n");
  std::string terms = "p(t)\n1 p(";
  for (int i = 0; i < 1000; ++i) terms += "f(";
  EXPECT_NE(errors_of(terms + "x)\n").find("nested more than 200 levels deep"), std::string::npos);
  // 150 levels are fine.
  auto ok = parse_mln("p(t)\n1 " + std::string(150, '(') + "p(x)" + std::string(150, ')') + "\n");
  EXPECT_FALSE(ok.diags.has_errors()) << ok.rendered;
}

TEST(MlnErrors, ErrorCapIsHonoured) {
  std::string text = "p(t)\n";
  for (int i = 0; i < 10; ++i) text += "1 p(x) %\n";
  SourceManager sm;
  Diagnostics d(WarningOptions{}, 3);
  parse_mln_text("cap.mln", text, sm, d);
  EXPECT_EQ(d.error_count(), 10u);
  EXPECT_EQ(d.sorted().size(), 3u);
}

}  // namespace
}  // namespace ksmc::grammar
