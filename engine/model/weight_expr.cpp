// Weight expressions (DESIGN.md "Language"): numbers, unary minus, + - * /, log/logx/exp.
#include <cmath>
#include <limits>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

namespace {

std::string number_text(double v) { return fmt::format("{}", v); }

}  // namespace

bool uses_domain_size(const ast::Expr& e) {
  if (e.kind == ast::Expr::Kind::Call && e.function == "domSize" && e.args.empty()) return true;
  for (const ast::Expr& a : e.args) {
    if (uses_domain_size(a)) return true;
  }
  return false;
}

std::optional<double> evaluate_weight(const ast::Expr& e, grammar::Diagnostics& diags,
                                      const Model* domains) {
  using Kind = ast::Expr::Kind;
  if (e.kind == Kind::Number) return e.value;
  if (e.kind == Kind::Call && e.function == "domSize" && e.args.empty()) {
    // ProbCog: the number of constants of the type (after the evidence is read).
    auto t = domains ? domains->find_type(e.type_name) : std::nullopt;
    if (!t) {
      diags.error(e.loc,
                  fmt::format("unknown type '{}' in 'domSize({})'", e.type_name, e.type_name));
      return std::nullopt;
    }
    return static_cast<double>(domains->type(*t).domain.size());
  }
  std::vector<double> args;
  for (const ast::Expr& a : e.args) {
    auto v = evaluate_weight(a, diags, domains);
    if (!v) return std::nullopt;
    args.push_back(*v);
  }
  auto need = [&](std::size_t n, const char* what) {
    if (args.size() == n) return true;
    diags.error(e.loc, fmt::format("{} takes {} argument{} but is given {}", what, n,
                                   n == 1 ? "" : "s", args.size()));
    return false;
  };
  switch (e.kind) {
    case Kind::Number:
      return e.value;
    case Kind::Neg:
      if (!need(1, "unary '-'")) return std::nullopt;
      return -args[0];
    case Kind::Add:
    case Kind::Sub:
    case Kind::Mul:
      if (!need(2, "an arithmetic operator")) return std::nullopt;
      if (e.kind == Kind::Add) return args[0] + args[1];
      if (e.kind == Kind::Sub) return args[0] - args[1];
      return args[0] * args[1];
    case Kind::Div:
      if (!need(2, "'/'")) return std::nullopt;
      if (args[1] == 0.0) {
        diags.error(e.loc, "division by zero in weight expression");
        return std::nullopt;
      }
      return args[0] / args[1];
    case Kind::Call: {
      const std::string& f = e.function;
      if (f == "log" || f == "logx") {
        if (!need(1, ("'" + f + "'").c_str())) return std::nullopt;
        // log(0) = -inf: the formula is hard false (pracmln's logx convention).
        if (args[0] == 0.0) return -std::numeric_limits<double>::infinity();
        if (args[0] < 0.0) {
          diags.error(e.loc, fmt::format("{} of a negative number ({}) in weight expression", f,
                                         number_text(args[0])));
          return std::nullopt;
        }
        return std::log(args[0]);
      }
      if (f == "exp") {
        if (!need(1, "'exp'")) return std::nullopt;
        return std::exp(args[0]);
      }
      diags.error(e.loc, fmt::format("unknown function '{}' in weight expression (known: log, "
                                     "logx, exp, domSize)",
                                     f));
      return std::nullopt;
    }
  }
  diags.error(e.loc, "malformed weight expression");
  return std::nullopt;
}

}  // namespace ksmc::engine::detail
