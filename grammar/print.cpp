// Fully parenthesized printing: every n-ary/binary connective and every quantifier is wrapped
// in parentheses, so the text reads the same in the Alchemy and the pracmln dialect and parses
// back to an equal AST (ast::Formula's == ignores locations and the parenthesized flag).

#include <charconv>
#include <cmath>

#include "grammar/parse.hpp"

namespace ksmc::grammar {

namespace {

std::string number_text(double v) {
  // Parenthesized: `inf p(x)` would read as the declaration of a function p returning inf.
  if (std::isinf(v)) return v > 0 ? "(inf)" : "(-inf)";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string join_terms(const std::vector<ast::Term>& terms) {
  std::string out;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (i > 0) out += ", ";
    out += print_term(terms[i]);
  }
  return out;
}

std::string print_domain(const ast::DomainDecl& d) {
  std::string out = d.type + " = {";
  if (d.is_range) {
    out += std::to_string(d.range_begin) + ", ..., " + std::to_string(d.range_end);
  } else {
    out += join_terms(d.constants);
  }
  return out + "}";
}

std::string print_weighted(const ast::FormulaDecl& d) {
  std::string out;
  if (!d.unique_variables.empty()) {
    out += "#unique{";
    for (std::size_t i = 0; i < d.unique_variables.size(); ++i) {
      out += (i == 0 ? "+?" : ", +?") + d.unique_variables[i];
    }
    out += "}\n";
  }
  if (d.probability_constraint) {
    return "P(" + print_formula(d.formula) + ") = " + number_text(d.probability);
  }
  if (!d.weight_variable.empty()) out += d.weight_variable + ": ";
  if (d.has_weight) out += (d.fixed ? "@" : "") + print_expr(d.weight) + " ";
  // An unweighted soft atom alone on its line, `p(x)` or `p()`, would read back as a declaration.
  const bool bare_atom = !d.has_weight && !d.hard && d.weight_variable.empty() &&
                         d.formula.kind == ast::Formula::Kind::Atom;
  out += bare_atom ? "(" + print_formula(d.formula) + ")" : print_formula(d.formula);
  if (d.hard) out += ".";
  return out;
}

}  // namespace

std::string print_term(const ast::Term& t) {
  if (t.kind == ast::Term::Kind::Function && (t.name == "++" || t.name == "--") &&
      t.args.size() == 1) {
    return print_term(t.args[0]) + t.name;  // LoMRF successor
  }
  if (t.kind == ast::Term::Kind::Function && t.name == "[]") return "[" + t.expression + "]";
  std::string out;
  if (t.plus) out += '+';
  if (t.exist_unique) out += '?';
  if (t.quoted) {
    out += '"' + t.name + '"';
  } else {
    out += t.name;
  }
  if (t.kind == ast::Term::Kind::Function) out += "(" + join_terms(t.args) + ")";
  return out;
}

std::string print_formula(const ast::Formula& f) {
  using K = ast::Formula::Kind;
  auto nary = [&](const char* op) {
    std::string out = "(";
    for (std::size_t i = 0; i < f.children.size(); ++i) {
      if (i > 0) out += op;
      out += print_formula(f.children[i]);
    }
    return out + ")";
  };
  switch (f.kind) {
    case K::Atom:
      return (f.star ? "*" : "") + f.predicate + "(" + join_terms(f.args) + ")";
    case K::Equal:
    case K::NotEqual: {
      std::string lhs = f.args.size() > 0 ? print_term(f.args[0]) : "";
      std::string rhs = f.args.size() > 1 ? print_term(f.args[1]) : "";
      return lhs + (f.kind == K::Equal ? " = " : " != ") + rhs;
    }
    case K::Not: {
      if (f.children.empty()) return "!()";
      const ast::Formula& c = f.children[0];
      if (c.kind == K::Equal || c.kind == K::NotEqual) return "!(" + print_formula(c) + ")";
      return "!" + print_formula(c);
    }
    case K::And:
      return nary(" ^ ");
    case K::Or:
      return nary(" v ");
    case K::Implies:
      return nary(" => ");
    case K::Iff:
      return nary(" <=> ");
    case K::Exists:
    case K::Forall: {
      std::string out = f.kind == K::Exists ? "(EXIST " : "(FORALL ";
      out += join_terms(f.variables) + " ";
      out += f.children.empty() ? "" : print_formula(f.children[0]);
      return out + ")";
    }
  }
  return {};
}

std::string print_expr(const ast::Expr& e) {
  using K = ast::Expr::Kind;
  auto bin = [&](const char* op) {
    if (e.args.size() != 2) return std::string("()");
    return "(" + print_expr(e.args[0]) + op + print_expr(e.args[1]) + ")";
  };
  switch (e.kind) {
    case K::Number:
      return number_text(e.value);
    case K::Neg:
      return "-(" + (e.args.empty() ? std::string() : print_expr(e.args[0])) + ")";
    case K::Add:
      return bin(" + ");
    case K::Sub:
      return bin(" - ");
    case K::Mul:
      return bin(" * ");
    case K::Div:
      return bin(" / ");
    case K::Call: {
      if (e.function == "domSize" && e.args.empty()) return "domSize(" + e.type_name + ")";
      std::string out = e.function + "(";
      for (std::size_t i = 0; i < e.args.size(); ++i) {
        if (i > 0) out += ", ";
        out += print_expr(e.args[i]);
      }
      return out + ")";
    }
  }
  return {};
}

std::string print_mln(const ast::MlnFile& file) {
  std::string out;
  for (const ast::Statement& s : file.statements) {
    switch (s.kind) {
      case ast::Statement::Kind::Domain:
        out += print_domain(s.domain);
        break;
      case ast::Statement::Kind::Predicate: {
        const ast::PredicateDecl& p = s.predicate;
        if (p.fuzzy) out += "#fuzzy\n";
        out += (p.closed_world ? "*" : "") + p.name + "(";
        for (std::size_t i = 0; i < p.args.size(); ++i) {
          if (i > 0) out += ", ";
          out += p.args[i].type;
          if (p.args[i].marker == ast::ArgDecl::Marker::ExactlyOne) out += '!';
          if (p.args[i].marker == ast::ArgDecl::Marker::AtMostOne) out += '?';
        }
        out += ")";
        if (!p.definition.empty()) out += " := [" + p.definition + "]";  // RockIt
        break;
      }
      case ast::Statement::Kind::Function: {
        const ast::FunctionDecl& f = s.function;
        out += f.return_type + " " + f.name + "(";
        for (std::size_t i = 0; i < f.arg_types.size(); ++i) {
          if (i > 0) out += ", ";
          out += f.arg_types[i];
        }
        out += ")";
        break;
      }
      case ast::Statement::Kind::Formula:
        out += print_weighted(s.formula);
        break;
    }
    out += '\n';
  }
  return out;
}

std::string print_db(const ast::DbFile& file) {
  std::string out;
  for (std::size_t i = 0; i < file.databases.size(); ++i) {
    if (i > 0) out += "---\n";
    const ast::Database& db = file.databases[i];
    for (const ast::DomainDecl& d : db.domains) out += print_domain(d) + "\n";
    for (const ast::EvidenceAtom& a : db.atoms) {
      if (a.is_function) {
        out +=
            print_term(a.function_value) + " = " + a.predicate + "(" + join_terms(a.args) + ")\n";
        continue;
      }
      if (a.soft) out += number_text(a.probability) + " ";
      if (a.truth == ast::EvidenceAtom::Truth::False) out += '!';
      if (a.truth == ast::EvidenceAtom::Truth::Unknown) out += '?';
      out += a.predicate + "(" + join_terms(a.args) + ")\n";
    }
  }
  return out;
}

}  // namespace ksmc::grammar
