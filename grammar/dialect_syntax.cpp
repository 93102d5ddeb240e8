// RockIt/Tuffy `conf:` weights, RockIt cardinality constraints and LoMRF definite clauses with
// LoMRF's predicate completion (see dialect_syntax.hpp, docs/dialects.md).

#include "grammar/dialect_syntax.hpp"

#include <cctype>
#include <cstdlib>
#include <map>
#include <set>

namespace ksmc::grammar::detail {

namespace {

using Kind = ast::Formula::Kind;

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

std::size_t word_end(std::string_view s, std::size_t i, std::size_t e) {
  while (i < e && ident_char(s[i])) ++i;
  return i;
}

StatementRange trimmed(std::string_view s, std::size_t b, std::size_t e) {
  b = skip_space(s, b, e);
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])) != 0) --e;
  return {b, e};
}

bool find_cardinality(std::string_view s, StatementRange r, DialectShape& out) {
  std::size_t i = r.begin + 1;
  while (true) {
    i = skip_space(s, i, r.end);
    std::size_t e = word_end(s, i, r.end);
    if (e == i || std::islower(static_cast<unsigned char>(s[i])) == 0) return false;
    out.variables.emplace_back(s.substr(i, e - i));
    i = skip_space(s, e, r.end);
    if (i < r.end && s[i] == ',') {
      ++i;
      continue;
    }
    if (i < r.end && s[i] == '|') break;
    return false;
  }
  const std::size_t clause_begin = i + 1;
  // The bound: digits at the end, after `<=`, `>=` or `=`.
  std::size_t k = r.end;
  while (k > clause_begin && std::isdigit(static_cast<unsigned char>(s[k - 1])) != 0) --k;
  if (k == r.end) return false;
  out.bound_at = k;
  out.bound = std::stoll(std::string(s.substr(k, r.end - k)));
  std::size_t op_end = k;
  while (op_end > clause_begin && std::isspace(static_cast<unsigned char>(s[op_end - 1])) != 0) {
    --op_end;
  }
  if (op_end < clause_begin + 2) return false;
  if (s.substr(op_end - 2, 2) == "<=" || s.substr(op_end - 2, 2) == ">=") {
    out.relation = std::string(s.substr(op_end - 2, 2));
    out.first = trimmed(s, clause_begin, op_end - 2);
  } else if (s[op_end - 1] == '=') {
    out.relation = "=";
    out.first = trimmed(s, clause_begin, op_end - 1);
  } else {
    return false;
  }
  out.kind = DialectShape::Kind::Cardinality;
  out.at = r.begin;
  return true;
}

// --- renaming --------------------------------------------------------------------------------

using Renaming = std::map<std::string, std::string>;

void rename_term(ast::Term& t, const Renaming& map) {
  if (t.kind == ast::Term::Kind::Variable) {
    if (auto it = map.find(t.name); it != map.end()) t.name = it->second;
  }
  for (ast::Term& a : t.args) rename_term(a, map);
}

void rename(ast::Formula& f, const Renaming& map) {
  for (ast::Term& t : f.args) rename_term(t, map);
  for (ast::Term& t : f.variables) rename_term(t, map);
  for (ast::Formula& c : f.children) rename(c, map);
}

void collect_term_vars(const ast::Term& t, std::vector<std::string>& out) {
  if (t.kind == ast::Term::Kind::Variable) {
    for (const std::string& v : out) {
      if (v == t.name) return;
    }
    out.push_back(t.name);
  }
  for (const ast::Term& a : t.args) collect_term_vars(a, out);
}

/// Free variables in order of first occurrence.
void collect_vars(const ast::Formula& f, std::vector<std::string>& out,
                  std::set<std::string>& bound) {
  std::vector<std::string> added;
  if (f.kind == Kind::Exists || f.kind == Kind::Forall) {
    for (const ast::Term& v : f.variables) {
      if (bound.insert(v.name).second) added.push_back(v.name);
    }
  }
  for (const ast::Term& t : f.args) {
    std::vector<std::string> vs;
    collect_term_vars(t, vs);
    for (const std::string& v : vs) {
      if (bound.count(v) != 0) continue;
      bool seen = false;
      for (const std::string& o : out) seen = seen || o == v;
      if (!seen) out.push_back(v);
    }
  }
  for (const ast::Formula& c : f.children) collect_vars(c, out, bound);
  for (const std::string& v : added) bound.erase(v);
}

std::vector<std::string> free_vars(const ast::Formula& f) {
  std::vector<std::string> out;
  std::set<std::string> bound;
  collect_vars(f, out, bound);
  return out;
}

/// A name not in `used`, made from `base`.
std::string fresh(const std::string& base, std::set<std::string>& used) {
  for (int i = 2;; ++i) {
    std::string name = base + "_" + std::to_string(i);
    if (used.insert(name).second) return name;
  }
}

ast::Formula node(Kind kind, std::vector<ast::Formula> children, SourceLoc loc) {
  ast::Formula f;
  f.kind = kind;
  f.loc = loc;
  f.children = std::move(children);
  return f;
}

ast::Formula join(Kind kind, std::vector<ast::Formula> parts, SourceLoc loc) {
  if (parts.size() == 1) return std::move(parts.front());
  return node(kind, std::move(parts), loc);
}

ast::Formula exists(const std::vector<std::string>& vars, ast::Formula body) {
  if (vars.empty()) return body;
  ast::Formula f = node(Kind::Exists, {}, body.loc);
  for (const std::string& v : vars) {
    ast::Term t;
    t.kind = ast::Term::Kind::Variable;
    t.name = v;
    t.loc = body.loc;
    f.variables.push_back(std::move(t));
  }
  f.children.push_back(std::move(body));
  return f;
}

// --- definite clauses ------------------------------------------------------------------------

/// The head's argument shape with variables numbered by first occurrence: the grouping key.
void shape_of(const ast::Term& t, std::map<std::string, int>& vars, std::string& out) {
  if (t.kind == ast::Term::Kind::Variable) {
    auto [it, added] = vars.emplace(t.name, static_cast<int>(vars.size()));
    out += "#" + std::to_string(it->second);
    return;
  }
  out += (t.quoted ? "\"" + t.name + "\"" : t.name);
  if (t.kind == ast::Term::Kind::Function) {
    out += '(';
    for (const ast::Term& a : t.args) {
      shape_of(a, vars, out);
      out += ',';
    }
    out += ')';
  }
}

std::string head_shape(const ast::Formula& head) {
  std::map<std::string, int> vars;
  std::string out = head.predicate + "(";
  for (const ast::Term& t : head.args) {
    shape_of(t, vars, out);
    out += ',';
  }
  return out + ")";
}

/// Pairs the variables of two heads of the same shape, position by position.
void pair_vars(const ast::Term& from, const ast::Term& to, Renaming& map) {
  if (from.kind == ast::Term::Kind::Variable) {
    map.emplace(from.name, to.name);
    return;
  }
  for (std::size_t i = 0; i < from.args.size() && i < to.args.size(); ++i) {
    pair_vars(from.args[i], to.args[i], map);
  }
}

bool is_literal(const ast::Formula& f) {
  if (f.kind == Kind::Atom || f.kind == Kind::Equal || f.kind == Kind::NotEqual) return true;
  return f.kind == Kind::Not && f.children.size() == 1 && is_literal(f.children[0]);
}

}  // namespace

DialectShape find_dialect_shape(std::string_view s, StatementRange r) {
  DialectShape out;
  if (r.begin >= r.end) return out;
  if (s[r.begin] == '|') {
    DialectShape card;
    if (find_cardinality(s, r, card)) return card;
    return out;
  }
  // `name:` (not `:-`, `:=`) at the start.
  std::size_t e = word_end(s, r.begin, r.end);
  // ProbCog/pracmln `P(F) = p`.
  if (e == r.begin + 1 && s[r.begin] == 'P') {
    std::size_t open = skip_space(s, e, r.end);
    if (open < r.end && s[open] == '(') {
      std::size_t depth = 0, k = open;
      bool in_quote = false;
      for (; k < r.end; ++k) {
        if (s[k] == '"') in_quote = !in_quote;
        if (in_quote) continue;
        if (s[k] == '(') ++depth;
        if (s[k] == ')' && --depth == 0) break;
      }
      std::size_t eq = k < r.end ? skip_space(s, k + 1, r.end) : r.end;
      if (eq < r.end && s[eq] == '=' && (eq + 1 >= r.end || s[eq + 1] != '>')) {
        out.kind = DialectShape::Kind::ProbabilityConstraint;
        out.at = r.begin;
        out.first = trimmed(s, open + 1, k);
        out.second = trimmed(s, eq + 1, r.end);
        const std::string text(s.substr(out.second.begin, out.second.end - out.second.begin));
        char* end = nullptr;
        const double p = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
        if (!text.empty() && end == text.c_str() + text.size()) {
          out.probability = p;
          out.probability_text = text;
        }
        return out;
      }
    }
  }
  if (e > r.begin && std::isdigit(static_cast<unsigned char>(s[r.begin])) == 0) {
    std::size_t c = skip_space(s, e, r.end);
    if (c < r.end && s[c] == ':' && (c + 1 >= r.end || (s[c + 1] != '-' && s[c + 1] != '='))) {
      out.kind = DialectShape::Kind::WeightVariable;
      out.at = r.begin;
      out.weight_variable = std::string(s.substr(r.begin, e - r.begin));
      out.first = trimmed(s, c + 1, r.end);
      return out;
    }
  }
  bool quoted = false;
  for (std::size_t i = r.begin; i + 1 < r.end; ++i) {
    if (s[i] == '"') quoted = !quoted;
    if (!quoted && s[i] == ':' && s[i + 1] == '-') {
      out.kind = DialectShape::Kind::DefiniteClause;
      out.at = i;
      out.first = trimmed(s, r.begin, i);
      out.second = trimmed(s, i + 2, r.end);
      return out;
    }
  }
  return out;
}

std::optional<std::string> cardinality_formula(const DialectShape& shape, ast::FormulaDecl& decl) {
  if (decl.has_weight || decl.hard) {
    return "a cardinality constraint's clause takes no weight and no '.'";
  }
  if (shape.relation != "<=" || shape.bound > 1) {
    return "cardinality constraints other than '<= 0' and '<= 1' are not supported yet";
  }
  // The condition: the atoms of the negative literals and the disjunction of the positive ones.
  std::vector<ast::Formula> literals;
  if (decl.formula.kind == Kind::Or) {
    literals = decl.formula.children;
  } else {
    literals.push_back(decl.formula);
  }
  std::vector<ast::Formula> condition, positive;
  for (ast::Formula& l : literals) {
    if (!is_literal(l)) return "the formula of a cardinality constraint must be a clause";
    if (l.kind == Kind::Not) {
      condition.push_back(std::move(l.children[0]));
    } else {
      positive.push_back(std::move(l));
    }
  }
  const SourceLoc loc = decl.formula.loc;
  if (!positive.empty()) condition.push_back(join(Kind::Or, std::move(positive), loc));
  ast::Formula p = join(Kind::And, std::move(condition), loc);
  const std::vector<std::string> vars = free_vars(p);
  for (const std::string& v : shape.variables) {
    bool found = false;
    for (const std::string& o : vars) found = found || o == v;
    if (!found) return "the counted variable '" + v + "' does not occur in the clause";
  }
  decl.hard = true;
  if (shape.bound == 0) {
    decl.formula = node(Kind::Not, {std::move(p)}, loc);
    return std::nullopt;
  }
  std::set<std::string> used(vars.begin(), vars.end());
  Renaming copy;
  std::vector<ast::Formula> same;
  for (const std::string& v : shape.variables) {
    copy[v] = fresh(v, used);
    ast::Formula eq = node(Kind::Equal, {}, loc);
    ast::Term a, b;
    a.kind = b.kind = ast::Term::Kind::Variable;
    a.name = v;
    b.name = copy[v];
    a.loc = b.loc = loc;
    eq.args = {a, b};
    same.push_back(std::move(eq));
  }
  ast::Formula p2 = p;
  rename(p2, copy);
  ast::Formula both = node(Kind::Not, {node(Kind::And, {std::move(p), std::move(p2)}, loc)}, loc);
  decl.formula = node(Kind::Or, {std::move(both), join(Kind::And, std::move(same), loc)}, loc);
  return std::nullopt;
}

DefiniteResult definite_clause(ast::FormulaDecl head, ast::FormulaDecl body) {
  DefiniteResult out;
  if (head.formula.kind != Kind::Atom || head.formula.star || head.hard) {
    out.error = "the head of a definite clause must be one positive atom";
    out.error_loc = head.formula.loc;
    return out;
  }
  if (body.has_weight) {
    out.error = "a weight goes before the head of a definite clause";
    out.error_loc = body.weight.loc;
    return out;
  }
  bool conjunction = is_literal(body.formula);
  if (body.formula.kind == Kind::And) {
    conjunction = true;
    for (const ast::Formula& c : body.formula.children) conjunction = conjunction && is_literal(c);
  }
  if (!conjunction) {
    out.error = "the body of a definite clause must be a literal or a conjunction of literals";
    out.error_loc = body.formula.loc;
    return out;
  }
  ast::FormulaDecl d = std::move(head);
  const SourceLoc loc = d.formula.loc;
  d.hard = body.hard;
  d.definite = true;
  d.formula = node(Kind::Implies, {std::move(body.formula), std::move(d.formula)}, loc);
  out.decl = std::move(d);
  return out;
}

void complete_definitions(ast::MlnFile& file) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < file.statements.size(); ++i) {
    const ast::Statement& s = file.statements[i];
    if (s.kind != ast::Statement::Kind::Formula || !s.formula.definite) continue;
    std::string key = head_shape(s.formula.formula.children[1]);
    if (groups[key].empty()) order.push_back(key);
    groups[key].push_back(i);
  }
  std::vector<ast::Statement> added;
  for (const std::string& key : order) {
    const std::vector<std::size_t>& members = groups[key];
    const ast::Formula head = file.statements[members.front()].formula.formula.children[1];
    std::vector<std::string> head_vars = free_vars(head);
    std::set<std::string> used(head_vars.begin(), head_vars.end());
    std::vector<ast::Formula> bodies;
    for (std::size_t i : members) {
      ast::FormulaDecl& decl = file.statements[i].formula;
      ast::Formula& body = decl.formula.children[0];
      const ast::Formula& own_head = decl.formula.children[1];
      std::vector<std::string> own_head_vars = free_vars(own_head);
      std::vector<std::string> body_only;
      for (const std::string& v : free_vars(body)) {
        bool in_head = false;
        for (const std::string& h : own_head_vars) in_head = in_head || h == v;
        if (!in_head) body_only.push_back(v);
      }
      // The body in the completion, with the variables of the first clause's head.
      Renaming map;
      for (std::size_t a = 0; a < own_head.args.size(); ++a) {
        pair_vars(own_head.args[a], head.args[a], map);
      }
      std::vector<std::string> renamed_only;
      for (const std::string& v : body_only) {
        std::string name = used.count(v) != 0 ? fresh(v, used) : v;
        used.insert(name);
        map[v] = name;
        renamed_only.push_back(name);
      }
      ast::Formula completed = body;
      rename(completed, map);
      bodies.push_back(exists(renamed_only, std::move(completed)));
      // LoMRF: `w (EXIST z body) => head` for the variables only in the body.
      if (!body_only.empty()) body = exists(body_only, std::move(body));
    }
    ast::Statement s;
    s.kind = ast::Statement::Kind::Formula;
    s.formula.hard = true;
    s.formula.loc = file.statements[members.front()].formula.loc;
    s.formula.formula =
        node(Kind::Implies, {head, join(Kind::Or, std::move(bodies), head.loc)}, head.loc);
    added.push_back(std::move(s));
  }
  // LoMRF: the definitions of a head predicate that are missing are false. With heads such as
  // `TerminatedAt(Loaded, t)` and `TerminatedAt(Alive, t)`, every other atom
  // (`TerminatedAt(Dead, t)`) is false: `TerminatedAt(a1, a2) => a1 = Loaded v a1 = Alive`.
  std::vector<std::string> preds;
  std::map<std::string, std::vector<ast::Formula>> shapes;
  for (const std::string& key : order) {
    const ast::Formula& head = file.statements[groups[key].front()].formula.formula.children[1];
    if (shapes[head.predicate].empty()) preds.push_back(head.predicate);
    shapes[head.predicate].push_back(head);
  }
  for (const std::string& pred : preds) {
    const std::vector<ast::Formula>& heads = shapes[pred];
    const std::size_t n = heads.front().args.size();
    std::vector<bool> constant_at(n, false);
    for (const ast::Formula& h : heads) {
      for (std::size_t j = 0; j < n && j < h.args.size(); ++j) {
        constant_at[j] = constant_at[j] || h.args[j].kind == ast::Term::Kind::Constant;
      }
    }
    std::vector<ast::Formula> cases;
    bool covers_all = false;
    const SourceLoc loc = heads.front().loc;
    std::vector<ast::Term> vars;
    for (std::size_t j = 0; j < n; ++j) {
      ast::Term v;
      v.kind = ast::Term::Kind::Variable;
      v.name = "lomrf_a" + std::to_string(j + 1);
      v.loc = loc;
      vars.push_back(std::move(v));
    }
    for (const ast::Formula& h : heads) {
      std::vector<ast::Formula> eqs;
      for (std::size_t j = 0; j < n && j < h.args.size(); ++j) {
        if (!constant_at[j] || h.args[j].kind != ast::Term::Kind::Constant) continue;
        ast::Formula eq = node(Kind::Equal, {}, loc);
        eq.args = {vars[j], h.args[j]};
        eqs.push_back(std::move(eq));
      }
      // A head with no constant where the others have one: it defines every atom (LoMRF then
      // generalizes the others, which ksmc does not do: the per-shape completions above stay).
      if (eqs.empty()) covers_all = true;
      cases.push_back(join(Kind::And, std::move(eqs), loc));
    }
    if (covers_all || cases.empty()) continue;
    ast::Formula atom = heads.front();
    atom.args = vars;
    ast::Statement st;
    st.kind = ast::Statement::Kind::Formula;
    st.formula.hard = true;
    st.formula.loc = loc;
    st.formula.formula =
        node(Kind::Implies, {std::move(atom), join(Kind::Or, std::move(cases), loc)}, loc);
    added.push_back(std::move(st));
  }
  for (ast::Statement& s : added) file.statements.push_back(std::move(s));
}

}  // namespace ksmc::grammar::detail

namespace ksmc::grammar::detail {

namespace {

bool has_prac_variable(const ast::Term& t) {
  if (t.kind == ast::Term::Kind::Variable && t.exist_unique) return true;
  for (const ast::Term& a : t.args) {
    if (has_prac_variable(a)) return true;
  }
  return false;
}

bool has_prac_variable(const ast::Formula& f) {
  for (const ast::Term& t : f.args) {
    if (has_prac_variable(t)) return true;
  }
  for (const ast::Term& t : f.variables) {
    if (t.exist_unique) return true;
  }
  for (const ast::Formula& c : f.children) {
    if (has_prac_variable(c)) return true;
  }
  return false;
}

const ast::Term* first_prac_variable(const ast::Term& t) {
  if (t.kind == ast::Term::Kind::Variable && t.exist_unique) return &t;
  for (const ast::Term& a : t.args) {
    if (const ast::Term* v = first_prac_variable(a)) return v;
  }
  return nullptr;
}

const ast::Term* first_prac_variable(const ast::Formula& f) {
  for (const std::vector<ast::Term>* terms : {&f.args, &f.variables}) {
    for (const ast::Term& t : *terms) {
      if (const ast::Term* v = first_prac_variable(t)) return v;
    }
  }
  for (const ast::Formula& c : f.children) {
    if (const ast::Term* v = first_prac_variable(c)) return v;
  }
  return nullptr;
}

void prac_term(ast::Term& t) {
  if (t.kind == ast::Term::Kind::Variable && !t.exist_unique) t.kind = ast::Term::Kind::Constant;
  for (ast::Term& a : t.args) prac_term(a);
}

void prac_formula(ast::Formula& f) {
  for (ast::Term& t : f.args) prac_term(t);
  for (ast::Formula& c : f.children) prac_formula(c);
}

}  // namespace

std::optional<std::pair<SourceLoc, std::string>> prac_variable_outside_pracmln(
    const ast::MlnFile& file) {
  for (const ast::Statement& s : file.statements) {
    if (s.kind != ast::Statement::Kind::Formula) continue;
    if (const ast::Term* v = first_prac_variable(s.formula.formula)) {
      return std::make_pair(v->loc, v->name);
    }
  }
  return std::nullopt;
}

void apply_prac_grammar(ast::MlnFile& file) {
  bool prac = false;
  for (const ast::Statement& s : file.statements) {
    prac =
        prac || (s.kind == ast::Statement::Kind::Formula && has_prac_variable(s.formula.formula));
  }
  if (!prac) return;
  for (ast::Statement& s : file.statements) {
    if (s.kind == ast::Statement::Kind::Formula) prac_formula(s.formula.formula);
  }
}

}  // namespace ksmc::grammar::detail
