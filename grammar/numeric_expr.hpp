#pragma once
/// RockIt's numeric extension (docs/dialects.md, RockIt): the expressions of numeric predicates
/// `sum(x, y, z) := [x + y == z]` and of arithmetic terms `p([x + 1])`. RockIt evaluates them
/// with EvalEx (Java BigDecimal, MathContext.DECIMAL32); this reads the same operators and
/// functions and evaluates in double precision, rounding every arithmetic result to 7
/// significant decimal digits as DECIMAL32 does.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ksmc::grammar::numeric {

struct Node {
  enum class Op {
    Number,
    Variable,
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
    Call
  };
  Op op = Op::Number;
  double value = 0;        ///< Number
  std::uint32_t var = 0;   ///< Variable: index into Expression::variables
  std::string function;    ///< Call: upper-case name (NOT, IF, MIN, MAX, ABS, ...)
  std::vector<Node> args;  ///< operands / call arguments
  std::size_t offset = 0;  ///< first byte in the expression text
};

struct Expression {
  Node root;
  std::vector<std::string> variables;  ///< in order of first occurrence
  /// True when the value is a truth value (a comparison, `&&`, `||`, NOT, or IF of those):
  /// RockIt's numeric predicate is true where its expression evaluates to 1.
  [[nodiscard]] bool is_boolean() const;
};

struct ParseError {
  std::size_t offset = 0;  ///< byte in the expression text
  std::string message;
};

/// Parses an expression (without the surrounding brackets): numbers, variables (identifiers),
/// `+ - * / % ^`, comparisons `== = != <> < <= > >=`, `&&` (also `&`), `||`, parentheses, and
/// EvalEx's functions NOT IF MIN MAX ABS ROUND FLOOR CEILING LOG LOG10 SQRT SIN COS TAN SINH
/// COSH TANH RAD DEG (any case, optionally written `fn:abs(...)`), constants PI TRUE FALSE.
/// Nullopt with `error` set otherwise.
std::optional<Expression> parse(std::string_view text, ParseError& error);

/// The value with `values[i]` for variable i; nullopt where EvalEx fails (division by zero, a
/// negative square root, the log of a non-positive number, a non-finite result).
std::optional<double> evaluate(const Expression& e, std::span<const double> values);

/// A constant's name read as a number (Java's Double.valueOf for the usual forms: `5`, `-1`,
/// `3.0`, `1.0E7`); nullopt when it is not one.
std::optional<double> number_of(std::string_view name);

/// How RockIt names the constant of a computed value: Java's Double.toString (`6.0`, `0.5`,
/// `1.0E7`, `-2.5E-4`).
std::string java_double_string(double v);

}  // namespace ksmc::grammar::numeric
