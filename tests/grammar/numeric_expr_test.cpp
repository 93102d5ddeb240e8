// RockIt's numeric expressions (grammar/numeric_expr.hpp): EvalEx's operators, precedence and
// functions, DECIMAL32 rounding, Java's Double.toString names, and located parse errors.
#include "grammar/numeric_expr.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ksmc::grammar::numeric {
namespace {

std::optional<double> eval(const std::string& text, std::vector<double> values = {}) {
  ParseError error;
  auto e = parse(text, error);
  EXPECT_TRUE(e) << text << ": " << error.message;
  if (!e) return std::nullopt;
  return evaluate(*e, values);
}

TEST(NumericExpr, VariablesInOrderOfFirstUse) {
  ParseError error;
  auto e = parse("x + y == z && x > 0", error);
  ASSERT_TRUE(e) << error.message;
  EXPECT_EQ(e->variables, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_TRUE(e->is_boolean());
  EXPECT_EQ(evaluate(*e, std::vector<double>{1, 1, 2}), 1.0);
  EXPECT_EQ(evaluate(*e, std::vector<double>{1, 1, 1}), 0.0);
}

TEST(NumericExpr, PrecedenceAsEvalEx) {
  EXPECT_EQ(eval("1 + 2 * 3"), 7.0);
  EXPECT_EQ(eval("(1 + 2) * 3"), 9.0);
  EXPECT_EQ(eval("2 ^ 3 ^ 2"), 512.0);  // right-associative
  EXPECT_EQ(eval("7 % 3"), 1.0);
  EXPECT_EQ(eval("10 - 4 - 3"), 3.0);  // left-associative
  EXPECT_EQ(eval("1 + 1 == 2 && 3 > 2 || 0"), 1.0);
  EXPECT_EQ(eval("-3 + 10"), 7.0);
}

TEST(NumericExpr, FunctionsAnyCaseAndTheFnPrefix) {
  EXPECT_EQ(eval("max(0, s - 10)", {3}), 0.0);
  EXPECT_EQ(eval("MIN(x, y)", {4, 2}), 2.0);
  EXPECT_EQ(eval("fn:abs(x + y) > 0", {-1, -2}), 1.0);
  EXPECT_EQ(eval("fn:sqrt(x) > 10", {101}), 1.0);
  EXPECT_EQ(eval("fn:sqrt(x) > 10", {4}), 0.0);
  EXPECT_EQ(eval("NOT(1 == 2)"), 1.0);
  EXPECT_EQ(eval("IF(x > 1, 10, 20)", {2}), 10.0);
  EXPECT_EQ(eval("floor(2.7) + ceiling(2.2)"), 5.0);
  EXPECT_EQ(eval("round(2.5, 0)"), 2.0);                         // HALF_EVEN, as DECIMAL32
  EXPECT_EQ(eval("(l1 < l2) & (u1 == u2)", {1, 2, 3, 3}), 1.0);  // '&' of the older files
}

TEST(NumericExpr, Decimal32Rounding) {
  // EvalEx computes in 7 significant decimal digits: 0.1 + 0.2 is exactly 0.3 there.
  EXPECT_EQ(eval("0.1 + 0.2 == 0.3"), 1.0);
  EXPECT_EQ(eval("1 / 3"), 0.3333333);
}

TEST(NumericExpr, NoValueWhereEvalExFails) {
  EXPECT_FALSE(eval("x / y", {1, 0}));
  EXPECT_FALSE(eval("sqrt(0 - 1)"));
  EXPECT_FALSE(eval("log(0)"));
}

TEST(NumericExpr, ArithmeticIsNotBoolean) {
  ParseError error;
  EXPECT_FALSE(parse("x + 1", error)->is_boolean());
  EXPECT_TRUE(parse("NOT(x)", error)->is_boolean());
}

TEST(NumericExpr, ErrorsWithTheirOffsets) {
  ParseError error;
  EXPECT_FALSE(parse("x +", error));
  EXPECT_EQ(error.offset, 3u);
  EXPECT_FALSE(parse("foo(x)", error));
  EXPECT_EQ(error.message, "unknown function 'foo'");
  EXPECT_FALSE(parse("max(x)", error));
  EXPECT_EQ(error.message, "max() takes 2 arguments, not 1");
  EXPECT_FALSE(parse("(x + 1", error));
  EXPECT_EQ(error.message, "expected ')'");
  EXPECT_FALSE(parse("x $ y", error));
  EXPECT_EQ(error.offset, 2u);
  EXPECT_FALSE(parse("random() > 0.5", error));
  EXPECT_FALSE(parse("", error));
}

TEST(NumericExpr, JavaDoubleNames) {
  EXPECT_EQ(java_double_string(6), "6.0");
  EXPECT_EQ(java_double_string(0), "0.0");
  EXPECT_EQ(java_double_string(-2.5), "-2.5");
  EXPECT_EQ(java_double_string(0.001), "0.001");
  EXPECT_EQ(java_double_string(0.0001), "1.0E-4");
  EXPECT_EQ(java_double_string(1234567), "1234567.0");
  EXPECT_EQ(java_double_string(1e7), "1.0E7");
  EXPECT_EQ(java_double_string(12345678), "1.2345678E7");
  EXPECT_EQ(java_double_string(0.3333333), "0.3333333");
}

TEST(NumericExpr, ConstantsAsNumbers) {
  EXPECT_EQ(number_of("5"), 5.0);
  EXPECT_EQ(number_of("-1"), -1.0);
  EXPECT_EQ(number_of("3.0"), 3.0);
  EXPECT_EQ(number_of("1.0E7"), 1e7);
  EXPECT_FALSE(number_of("WW"));
  EXPECT_FALSE(number_of("inf"));
  EXPECT_FALSE(number_of(""));
}

}  // namespace
}  // namespace ksmc::grammar::numeric
