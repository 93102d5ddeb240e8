#include "grammar/numeric_expr.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace ksmc::grammar::numeric {

namespace {

using Op = Node::Op;

struct FunctionInfo {
  const char* name;
  int min_args;
  int max_args;
};
constexpr FunctionInfo kFunctions[] = {
    {"NOT", 1, 1},   {"IF", 3, 3},    {"MIN", 2, 2},     {"MAX", 2, 2}, {"ABS", 1, 1},
    {"ROUND", 2, 2}, {"FLOOR", 1, 1}, {"CEILING", 1, 1}, {"LOG", 1, 1}, {"LOG10", 1, 1},
    {"SQRT", 1, 1},  {"SIN", 1, 1},   {"COS", 1, 1},     {"TAN", 1, 1}, {"SINH", 1, 1},
    {"COSH", 1, 1},  {"TANH", 1, 1},  {"RAD", 1, 1},     {"DEG", 1, 1},
};

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

class Parser {
 public:
  Parser(std::string_view text, Expression& out, ParseError& error)
      : s_(text), out_(out), error_(error) {}

  bool run() {
    skip();
    if (pos_ >= s_.size()) return fail(pos_, "empty expression");
    if (!parse_or(out_.root)) return false;
    skip();
    if (pos_ < s_.size()) return fail(pos_, "unexpected '" + std::string(1, s_[pos_]) + "'");
    return true;
  }

 private:
  bool fail(std::size_t at, std::string message) {
    if (error_.message.empty()) error_ = ParseError{at, std::move(message)};
    return false;
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])) != 0) ++pos_;
  }
  bool take(std::string_view tok) {
    skip();
    if (s_.substr(pos_, tok.size()) != tok) return false;
    pos_ += tok.size();
    return true;
  }
  static Node binary(Op op, Node a, Node b) {
    Node n;
    n.op = op;
    n.offset = a.offset;
    n.args.push_back(std::move(a));
    n.args.push_back(std::move(b));
    return n;
  }

  bool parse_or(Node& out) {
    if (!parse_and(out)) return false;
    while (true) {
      skip();
      if (!take("||")) return true;
      Node rhs;
      if (!parse_and(rhs)) return false;
      out = binary(Op::Or, std::move(out), std::move(rhs));
    }
  }
  bool parse_and(Node& out) {
    if (!parse_cmp(out)) return false;
    while (true) {
      // `&&` (EvalEx) and `&` (the corpus's older numeric files).
      if (!take("&&") && !take("&")) return true;
      Node rhs;
      if (!parse_cmp(rhs)) return false;
      out = binary(Op::And, std::move(out), std::move(rhs));
    }
  }
  bool parse_cmp(Node& out) {
    if (!parse_add(out)) return false;
    while (true) {
      Op op;
      if (take("==")) {
        op = Op::Eq;
      } else if (take("!=") || take("<>")) {
        op = Op::Ne;
      } else if (take("<=")) {
        op = Op::Le;
      } else if (take(">=")) {
        op = Op::Ge;
      } else if (take("<")) {
        op = Op::Lt;
      } else if (take(">")) {
        op = Op::Gt;
      } else if (take("=")) {
        op = Op::Eq;
      } else {
        return true;
      }
      Node rhs;
      if (!parse_add(rhs)) return false;
      out = binary(op, std::move(out), std::move(rhs));
    }
  }
  bool parse_add(Node& out) {
    if (!parse_mul(out)) return false;
    while (true) {
      Op op;
      if (take("+")) {
        op = Op::Add;
      } else if (take("-")) {
        op = Op::Sub;
      } else {
        return true;
      }
      Node rhs;
      if (!parse_mul(rhs)) return false;
      out = binary(op, std::move(out), std::move(rhs));
    }
  }
  bool parse_mul(Node& out) {
    if (!parse_pow(out)) return false;
    while (true) {
      Op op;
      if (take("*")) {
        op = Op::Mul;
      } else if (take("/")) {
        op = Op::Div;
      } else if (take("%")) {
        op = Op::Mod;
      } else {
        return true;
      }
      Node rhs;
      if (!parse_pow(rhs)) return false;
      out = binary(op, std::move(out), std::move(rhs));
    }
  }
  bool parse_pow(Node& out) {
    if (!parse_unary(out)) return false;
    if (!take("^")) return true;
    Node rhs;
    if (!parse_pow(rhs)) return false;  // right-associative
    out = binary(Op::Pow, std::move(out), std::move(rhs));
    return true;
  }
  bool parse_unary(Node& out) {
    skip();
    const std::size_t at = pos_;
    if (take("-")) {
      Node operand;
      if (!parse_unary(operand)) return false;
      out = Node{};
      out.op = Op::Neg;
      out.offset = at;
      out.args.push_back(std::move(operand));
      return true;
    }
    if (take("+")) return parse_unary(out);
    return parse_primary(out);
  }
  bool parse_primary(Node& out) {
    skip();
    const std::size_t at = pos_;
    if (++depth_ > 200) return fail(at, "expression nested too deeply");
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth_};
    if (pos_ >= s_.size()) return fail(at, "expected a number, a variable or '(' at the end");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      if (!parse_or(out)) return false;
      if (!take(")")) return fail(pos_, "expected ')'");
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.') {
      std::size_t end = pos_;
      while (end < s_.size() &&
             (std::isdigit(static_cast<unsigned char>(s_[end])) != 0 || s_[end] == '.')) {
        ++end;
      }
      if (end < s_.size() && (s_[end] == 'e' || s_[end] == 'E')) {
        std::size_t k = end + 1;
        if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
        if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k])) != 0) {
          end = k;
          while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end])) != 0) ++end;
        }
      }
      auto v = number_of(s_.substr(pos_, end - pos_));
      if (!v)
        return fail(at, "malformed number '" + std::string(s_.substr(pos_, end - pos_)) + "'");
      out = Node{};
      out.op = Op::Number;
      out.value = *v;
      out.offset = at;
      pos_ = end;
      return true;
    }
    if (!ident_start(c)) return fail(at, "unexpected '" + std::string(1, c) + "'");
    std::size_t end = pos_;
    while (end < s_.size() && ident_char(s_[end])) ++end;
    std::string name(s_.substr(pos_, end - pos_));
    bool prefixed = false;
    // `fn:abs(...)`: the function prefix of the corpus's older numeric files.
    if (name == "fn" && end < s_.size() && s_[end] == ':') {
      std::size_t k = end + 1;
      if (k >= s_.size() || !ident_start(s_[k])) return fail(k, "expected a function after 'fn:'");
      end = k;
      while (end < s_.size() && ident_char(s_[end])) ++end;
      name = std::string(s_.substr(k, end - k));
      prefixed = true;
    }
    pos_ = end;
    skip();
    const bool call = pos_ < s_.size() && s_[pos_] == '(';
    const std::string up = upper(name);
    if (call || prefixed) {
      if (!call) return fail(pos_, "expected '(' after 'fn:" + name + "'");
      const FunctionInfo* f = nullptr;
      for (const FunctionInfo& info : kFunctions) {
        if (up == info.name) f = &info;
      }
      if (up == "RANDOM") {
        return fail(at, "RANDOM() is not supported (the model would change from run to run)");
      }
      if (!f) return fail(at, "unknown function '" + name + "'");
      ++pos_;
      out = Node{};
      out.op = Op::Call;
      out.function = up;
      out.offset = at;
      if (!take(")")) {
        while (true) {
          Node arg;
          if (!parse_or(arg)) return false;
          out.args.push_back(std::move(arg));
          if (take(",")) continue;
          if (take(")")) break;
          return fail(pos_, "expected ',' or ')' in the arguments of '" + name + "'");
        }
      }
      const int n = static_cast<int>(out.args.size());
      if (n < f->min_args || n > f->max_args) {
        return fail(at, name + "() takes " + std::to_string(f->min_args) + " argument" +
                            (f->min_args == 1 ? "" : "s") + ", not " + std::to_string(n));
      }
      return true;
    }
    out = Node{};
    out.offset = at;
    if (up == "PI" || up == "TRUE" || up == "FALSE") {
      out.op = Op::Number;
      out.value = up == "PI" ? std::numbers::pi : up == "TRUE" ? 1.0 : 0.0;
      return true;
    }
    out.op = Op::Variable;
    auto it = std::find(out_.variables.begin(), out_.variables.end(), name);
    out.var = static_cast<std::uint32_t>(it - out_.variables.begin());
    if (it == out_.variables.end()) out_.variables.push_back(name);
    return true;
  }

  std::string_view s_;
  Expression& out_;
  ParseError& error_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

bool boolean_node(const Node& n) {
  switch (n.op) {
    case Op::Eq:
    case Op::Ne:
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::And:
    case Op::Or:
      return true;
    case Op::Call:
      if (n.function == "NOT") return true;
      if (n.function == "IF") return boolean_node(n.args[1]) && boolean_node(n.args[2]);
      return false;
    default:
      return false;
  }
}

/// MathContext.DECIMAL32: 7 significant digits, half-even (on the binary value).
double round7(double v) {
  if (!std::isfinite(v) || v == 0) return v;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6e", v);
  return std::strtod(buf, nullptr);
}

std::optional<double> eval(const Node& n, std::span<const double> values) {
  auto arg = [&](std::size_t i) { return eval(n.args[i], values); };
  auto truth = [](bool b) { return std::optional<double>(b ? 1.0 : 0.0); };
  switch (n.op) {
    case Op::Number:
      return n.value;
    case Op::Variable:
      if (n.var >= values.size()) return std::nullopt;
      return values[n.var];
    case Op::Neg: {
      auto a = arg(0);
      if (!a) return std::nullopt;
      return -*a;
    }
    case Op::And:
    case Op::Or: {
      auto a = arg(0), b = arg(1);
      if (!a || !b) return std::nullopt;
      return n.op == Op::And ? truth(*a != 0 && *b != 0) : truth(*a != 0 || *b != 0);
    }
    case Op::Call:
      break;
    default: {
      auto a = arg(0), b = arg(1);
      if (!a || !b) return std::nullopt;
      const double x = *a, y = *b;
      double r = 0;
      switch (n.op) {
        case Op::Add:
          r = x + y;
          break;
        case Op::Sub:
          r = x - y;
          break;
        case Op::Mul:
          r = x * y;
          break;
        case Op::Div:
          if (y == 0) return std::nullopt;
          r = x / y;
          break;
        case Op::Mod:
          if (y == 0) return std::nullopt;
          r = std::fmod(x, y);
          break;
        case Op::Pow:
          r = std::pow(x, y);
          break;
        case Op::Eq:
          return truth(x == y);
        case Op::Ne:
          return truth(x != y);
        case Op::Lt:
          return truth(x < y);
        case Op::Le:
          return truth(x <= y);
        case Op::Gt:
          return truth(x > y);
        case Op::Ge:
          return truth(x >= y);
        default:
          return std::nullopt;
      }
      if (!std::isfinite(r)) return std::nullopt;
      return round7(r);
    }
  }
  // Calls.
  const std::string& f = n.function;
  if (f == "IF") {
    auto c = arg(0);
    if (!c) return std::nullopt;
    return arg(*c != 0 ? 1 : 2);
  }
  std::vector<double> a;
  for (std::size_t i = 0; i < n.args.size(); ++i) {
    auto v = arg(i);
    if (!v) return std::nullopt;
    a.push_back(*v);
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  double r = 0;
  if (f == "NOT") {
    return truth(a[0] == 0);
  } else if (f == "MIN") {
    r = std::min(a[0], a[1]);
  } else if (f == "MAX") {
    r = std::max(a[0], a[1]);
  } else if (f == "ABS") {
    r = std::fabs(a[0]);
  } else if (f == "ROUND") {
    // BigDecimal.setScale(precision, HALF_EVEN).
    const double scale = std::pow(10.0, std::trunc(a[1]));
    r = std::nearbyint(a[0] * scale) / scale;
  } else if (f == "FLOOR") {
    r = std::floor(a[0]);
  } else if (f == "CEILING") {
    r = std::ceil(a[0]);
  } else if (f == "LOG" || f == "LOG10") {
    if (a[0] <= 0) return std::nullopt;
    r = f == "LOG" ? std::log(a[0]) : std::log10(a[0]);
  } else if (f == "SQRT") {
    if (a[0] < 0) return std::nullopt;
    r = std::sqrt(a[0]);
  } else if (f == "SIN") {
    r = std::sin(a[0] * kDeg);
  } else if (f == "COS") {
    r = std::cos(a[0] * kDeg);
  } else if (f == "TAN") {
    r = std::tan(a[0] * kDeg);
  } else if (f == "SINH") {
    r = std::sinh(a[0]);
  } else if (f == "COSH") {
    r = std::cosh(a[0]);
  } else if (f == "TANH") {
    r = std::tanh(a[0]);
  } else if (f == "RAD") {
    r = a[0] * kDeg;
  } else if (f == "DEG") {
    r = a[0] / kDeg;
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(r)) return std::nullopt;
  return round7(r);
}

}  // namespace

bool Expression::is_boolean() const { return boolean_node(root); }

std::optional<Expression> parse(std::string_view text, ParseError& error) {
  Expression out;
  error = {};
  Parser p(text, out, error);
  if (!p.run()) return std::nullopt;
  return out;
}

std::optional<double> evaluate(const Expression& e, std::span<const double> values) {
  auto v = eval(e.root, values);
  if (v && *v == 0) v = 0.0;  // BigDecimal has no negative zero
  return v;
}

std::optional<double> number_of(std::string_view name) {
  std::string_view s = name;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  // Only decimal forms (from_chars would also read "inf", "nan" and hex with a format flag).
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0 && c != '.' && c != '-' && c != '+' &&
        c != 'e' && c != 'E') {
      return std::nullopt;
    }
  }
  double v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string java_double_string(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == 0) return std::signbit(v) ? "-0.0" : "0.0";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string s(buf, res.ptr);  // shortest round trip: "-1.2345e+03", "6e+00"
  const bool negative = s.front() == '-';
  if (negative) s.erase(0, 1);
  const std::size_t e = s.find('e');
  const int exponent = std::atoi(s.c_str() + e + 1);
  std::string digits;
  for (std::size_t i = 0; i < e; ++i) {
    if (s[i] != '.') digits += s[i];
  }
  std::string out;
  const double a = std::fabs(v);
  if (a >= 1e-3 && a < 1e7) {
    const int point = exponent + 1;  // digits before the decimal point
    if (point <= 0) {
      out = "0." + std::string(static_cast<std::size_t>(-point), '0') + digits;
    } else if (point >= static_cast<int>(digits.size())) {
      out = digits + std::string(static_cast<std::size_t>(point) - digits.size(), '0') + ".0";
    } else {
      out = digits.substr(0, static_cast<std::size_t>(point)) + "." +
            digits.substr(static_cast<std::size_t>(point));
    }
  } else {
    out = digits.substr(0, 1) + "." + (digits.size() > 1 ? digits.substr(1) : "0") + "E" +
          std::to_string(exponent);
  }
  return (negative ? "-" : "") + out;
}

}  // namespace ksmc::grammar::numeric
