#pragma once
/// Small constructors for grammar::ast values, so the model builder can be tested on ASTs built in
/// C++ (independent of the parser). Locations are in file 0; line/col as given.

#include <string>
#include <utility>
#include <vector>

#include "grammar/ast.hpp"

namespace ksmc::test {

namespace ast = grammar::ast;

inline grammar::SourceLoc at(std::uint32_t line, std::uint32_t col, std::uint32_t file = 0) {
  return grammar::SourceLoc{file, line, col};
}

inline ast::Term var(std::string name, grammar::SourceLoc loc = {}) {
  ast::Term t;
  t.kind = ast::Term::Kind::Variable;
  t.name = std::move(name);
  t.loc = loc;
  return t;
}
inline ast::Term plus_var(std::string name, grammar::SourceLoc loc = {}) {
  ast::Term t = var(std::move(name), loc);
  t.plus = true;
  return t;
}
inline ast::Term cst(std::string name, grammar::SourceLoc loc = {}) {
  ast::Term t;
  t.kind = ast::Term::Kind::Constant;
  t.name = std::move(name);
  t.loc = loc;
  return t;
}

inline ast::Formula atom(std::string pred, std::vector<ast::Term> args,
                         grammar::SourceLoc loc = {}) {
  ast::Formula f;
  f.kind = ast::Formula::Kind::Atom;
  f.predicate = std::move(pred);
  f.args = std::move(args);
  f.loc = loc;
  return f;
}
inline ast::Formula star(ast::Formula f) {
  f.star = true;
  return f;
}
inline ast::Formula node(ast::Formula::Kind kind, std::vector<ast::Formula> children,
                         grammar::SourceLoc loc = {}) {
  ast::Formula f;
  f.kind = kind;
  f.children = std::move(children);
  f.loc = loc.valid() ? loc : (f.children.empty() ? loc : f.children.front().loc);
  return f;
}
inline ast::Formula implies(ast::Formula a, ast::Formula b) {
  return node(ast::Formula::Kind::Implies, {std::move(a), std::move(b)});
}
inline ast::Formula iff(ast::Formula a, ast::Formula b) {
  return node(ast::Formula::Kind::Iff, {std::move(a), std::move(b)});
}
inline ast::Formula conj(std::vector<ast::Formula> c) {
  return node(ast::Formula::Kind::And, std::move(c));
}
inline ast::Formula disj(std::vector<ast::Formula> c) {
  return node(ast::Formula::Kind::Or, std::move(c));
}
inline ast::Formula negate(ast::Formula a, grammar::SourceLoc loc = {}) {
  return node(ast::Formula::Kind::Not, {std::move(a)}, loc);
}
inline ast::Formula equal(ast::Term a, ast::Term b, grammar::SourceLoc loc = {},
                          bool negated = false) {
  ast::Formula f;
  f.kind = negated ? ast::Formula::Kind::NotEqual : ast::Formula::Kind::Equal;
  f.args = {std::move(a), std::move(b)};
  f.loc = loc;
  return f;
}
inline ast::Formula exists(std::vector<ast::Term> vars, ast::Formula body,
                           grammar::SourceLoc loc = {}) {
  ast::Formula f = node(ast::Formula::Kind::Exists, {std::move(body)}, loc);
  f.variables = std::move(vars);
  return f;
}

inline ast::Expr num(double v, grammar::SourceLoc loc = {}) {
  ast::Expr e;
  e.value = v;
  e.loc = loc;
  return e;
}
inline ast::Expr op(ast::Expr::Kind kind, std::vector<ast::Expr> args,
                    grammar::SourceLoc loc = {}) {
  ast::Expr e;
  e.kind = kind;
  e.args = std::move(args);
  e.loc = loc;
  return e;
}
inline ast::Expr call(std::string fn, std::vector<ast::Expr> args, grammar::SourceLoc loc = {}) {
  ast::Expr e = op(ast::Expr::Kind::Call, std::move(args), loc);
  e.function = std::move(fn);
  return e;
}

/// Builds an .mln statement by statement.
struct MlnBuilder {
  ast::MlnFile file;
  MlnBuilder& domain(std::string type, std::vector<std::string> constants,
                     grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Domain;
    s.domain.type = std::move(type);
    for (auto& c : constants) s.domain.constants.push_back(cst(std::move(c), loc));
    s.domain.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  MlnBuilder& range(std::string type, long long from, long long to, grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Domain;
    s.domain.type = std::move(type);
    s.domain.is_range = true;
    s.domain.range_begin = from;
    s.domain.range_end = to;
    s.domain.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  /// Argument types may end in '!' (exactly one) or '?' (at most one).
  MlnBuilder& pred(std::string name, std::vector<std::string> types, grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Predicate;
    s.predicate.name = std::move(name);
    for (std::string& t : types) {
      ast::ArgDecl a;
      if (!t.empty() && t.back() == '!') a.marker = ast::ArgDecl::Marker::ExactlyOne;
      if (!t.empty() && t.back() == '?') a.marker = ast::ArgDecl::Marker::AtMostOne;
      if (a.marker != ast::ArgDecl::Marker::None) t.pop_back();
      a.type = t;
      a.loc = loc;
      s.predicate.args.push_back(a);
    }
    s.predicate.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  MlnBuilder& function(std::string ret, std::string name, std::vector<std::string> args,
                       grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Function;
    s.function.return_type = std::move(ret);
    s.function.name = std::move(name);
    s.function.arg_types = std::move(args);
    s.function.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  MlnBuilder& soft(ast::Expr w, ast::Formula f, grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Formula;
    s.formula.has_weight = true;
    s.formula.weight = std::move(w);
    s.formula.formula = std::move(f);
    s.formula.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  MlnBuilder& soft(double w, ast::Formula f, grammar::SourceLoc loc = {}) {
    return soft(num(w, loc), std::move(f), loc);
  }
  MlnBuilder& hard(ast::Formula f, grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Formula;
    s.formula.hard = true;
    s.formula.formula = std::move(f);
    s.formula.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
  MlnBuilder& unweighted(ast::Formula f, grammar::SourceLoc loc = {}) {
    ast::Statement s;
    s.kind = ast::Statement::Kind::Formula;
    s.formula.formula = std::move(f);
    s.formula.loc = loc;
    file.statements.push_back(std::move(s));
    return *this;
  }
};

/// Evidence atom: truth '+' true, '-' false, '?' unknown; a probability >= 0 makes it soft.
inline ast::EvidenceAtom ev(std::string pred, std::vector<ast::Term> args, char truth = '+',
                            grammar::SourceLoc loc = {}, double probability = -1) {
  ast::EvidenceAtom a;
  a.predicate = std::move(pred);
  a.args = std::move(args);
  a.truth = truth == '-'   ? ast::EvidenceAtom::Truth::False
            : truth == '?' ? ast::EvidenceAtom::Truth::Unknown
                           : ast::EvidenceAtom::Truth::True;
  if (probability >= 0) {
    a.soft = true;
    a.probability = probability;
  }
  a.loc = loc;
  return a;
}

inline ast::DbFile db(std::vector<ast::EvidenceAtom> atoms) {
  ast::DbFile f;
  f.databases.emplace_back();
  f.databases.back().atoms = std::move(atoms);
  return f;
}

}  // namespace ksmc::test
