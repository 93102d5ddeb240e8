// `.mln` files: statements, directives (#include), declarations and formulas.
//
// Which statement is which (tried in this order on each statement):
//  1. `#...` lines are directives: `#include "file"`; pracmln `#unique`, `#fixweight`, `#fuzzy`
//     and Alchemy's `#include "x.cpp"` are rejected as not supported yet.
//  2. `name = {...}` is a domain declaration.
//  3. `type name(type, ...)` is an Alchemy function declaration.
//  4. A *declaration-shaped* line is a predicate declaration when its predicate has not been
//     declared before (in this file or an include read before it). Declaration-shaped means:
//     an optional `*` (Tuffy closed world), a name, and a parenthesized list whose every
//     argument is a bare identifier with an optional `!` or `?` marker; no weight, no
//     connective, no trailing `.`. Identifiers of either case count, because RockIt and Tuffy
//     write type names like `Person`. So `Smokes(person)` declares Smokes, and a later
//     `Smokes(x)` is a formula without a weight.
//  5. Anything else is a formula `[@][weight] formula [.]`.

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "grammar/dialect_syntax.hpp"
#include "grammar/numeric_expr.hpp"
#include "grammar/parse.hpp"
#include "grammar/scan.hpp"
#include "grammar/x3/grammar.hpp"

namespace ksmc::grammar {

namespace {

namespace fs = std::filesystem;
using detail::ParseContext;
using detail::StatementRange;
using detail::SyntaxError;

struct MlnState {
  SourceManager& sources;
  Diagnostics& diags;
  const ParseOptions& options;
  std::set<std::string> declared;          // predicate names declared so far
  std::vector<std::string> include_stack;  // canonical paths of the files being read
  ast::MlnFile out;
  // pracmln `#unique{...}` / `#fixweight`: apply to the next formula.
  std::vector<std::string> next_unique;
  bool next_fixed = false;
  // pracmln `#fuzzy`: applies to the next predicate declaration (where it was written).
  std::optional<SourceLoc> next_fuzzy;
};

std::string canonical_name(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

bool is_quantifier_word(const std::string& s) {
  static const std::set<std::string> words = {"EXIST",  "Exist",  "exist",  "EXISTS", "Exists",
                                              "exists", "FORALL", "Forall", "forall"};
  return words.count(s) != 0;
}

void parse_source(MlnState& st, std::uint32_t file, const fs::path& dir, int depth);

/// A weight whose '(' is not closed before the formula starts (`(1/3 smokes(x)`,
/// `log(0.5 p(x)`): the offset of the formula's first byte and of the innermost open '('.
std::optional<std::pair<std::size_t, std::size_t>> unclosed_weight_paren(const std::string& text,
                                                                         StatementRange r) {
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  auto alpha = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  std::size_t i = r.begin;
  if (i < r.end && text[i] == '@') i = detail::skip_space(text, i + 1, r.end);
  std::size_t k = i;
  while (k < r.end && alpha(text[k])) ++k;
  const std::string fn = text.substr(i, k - i);
  if (!fn.empty() && fn != "log" && fn != "exp" && fn != "logx") return std::nullopt;
  k = detail::skip_space(text, k, r.end);
  if (k >= r.end || text[k] != '(') return std::nullopt;
  std::vector<std::size_t> open;
  bool number = false;
  for (std::size_t j = k; j < r.end; ++j) {
    const char c = text[j];
    if (c == '(') {
      open.push_back(j);
    } else if (c == ')') {
      if (open.size() <= 1) return std::nullopt;  // the weight's parentheses are closed
      open.pop_back();
    } else if (digit(c)) {
      number = true;
    } else if ((c == 'e' || c == 'E') && j > k && digit(text[j - 1]) && j + 1 < r.end &&
               (digit(text[j + 1]) || text[j + 1] == '-' || text[j + 1] == '+')) {
      continue;  // exponent
    } else if (std::string_view(" \t.+-*/").find(c) != std::string_view::npos) {
      continue;
    } else if (alpha(c) || c == '!' || c == '"') {
      if (!number) return std::nullopt;
      return std::make_pair(j, open.back());
    } else {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

/// `#include "file"` and the pracmln/Alchemy directives we recognise but do not support.
void handle_directive(MlnState& st, std::uint32_t file, const std::string& text, StatementRange r,
                      const fs::path& dir, int depth) {
  SourceLoc loc = st.sources.locate(file, r.begin);
  std::size_t k = r.begin + 1;
  while (k < r.end && (std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '_')) ++k;
  std::string word = text.substr(r.begin + 1, k - r.begin - 1);
  const bool pracmln = st.options.dialect == Dialect::Pracmln;
  if (word == "unique" && pracmln) {
    std::size_t open = text.find('{', k), close = text.find('}', k);
    if (open >= r.end || close >= r.end || close < open) {
      st.diags.error(loc, "expected '#unique{+?x, +?y}'");
      return;
    }
    std::string item;
    for (std::size_t i = open + 1; i <= close; ++i) {
      const char c = text[i];
      if (c == ',' || c == '}') {
        if (!item.empty()) st.next_unique.push_back(item);
        item.clear();
      } else if (c != ' ' && c != '\t' && c != '+' && c != '?') {
        item += c;
      }
    }
    return;
  }
  if (word == "fixweight" && pracmln) {
    st.next_fixed = true;
    return;
  }
  if (word == "fuzzy" && pracmln) {
    st.next_fuzzy = loc;
    return;
  }
  if (word == "unique" || word == "fixweight" || word == "fuzzy") {
    st.diags.error(loc, "pracmln '#" + word + "' needs --dialect pracmln");
    return;
  }
  if (word != "include") {
    st.diags.error(loc, "unknown directive '#" + word + "'; expected '#include \"file\"'");
    return;
  }
  std::size_t q = detail::skip_space(text, k, r.end);
  std::size_t close = q < r.end && text[q] == '"' ? text.find('"', q + 1) : std::string::npos;
  if (close == std::string::npos || close >= r.end) {
    st.diags.error(st.sources.locate(file, q), "expected a quoted file name after '#include'");
    return;
  }
  if (detail::skip_space(text, close + 1, r.end) != r.end) {
    st.diags.error(st.sources.locate(file, detail::skip_space(text, close + 1, r.end)),
                   "unexpected text after '#include \"...\"'");
    return;
  }
  std::string name = text.substr(q + 1, close - q - 1);
  if (name.size() >= 4 && name.substr(name.size() - 4) == ".cpp") {
    st.diags.error(loc, "linked-in C++ functions and predicates ('#include \"" + name +
                            "\"', Alchemy) are not supported yet");
    return;
  }
  fs::path path = (dir / name).lexically_normal();
  std::string canon = canonical_name(path);
  for (const std::string& open : st.include_stack) {
    if (open == canon) {
      st.diags.error(loc, "include cycle: '" + path.string() + "' is already being read");
      return;
    }
  }
  if (depth + 1 > st.options.max_include_depth) {
    st.diags.error(loc, "includes nested deeper than " +
                            std::to_string(st.options.max_include_depth) + " levels");
    return;
  }
  auto content = detail::read_whole_file(path.string());
  if (!content) {
    st.diags.error(loc,
                   "cannot open included file '" + name + "' (looked for '" + path.string() + "')");
    return;
  }
  std::uint32_t id = st.sources.add(path.string(), std::move(*content));
  st.include_stack.push_back(canon);
  parse_source(st, id, path.parent_path(), depth + 1);
  st.include_stack.pop_back();
}

/// Parses one statement that is not a directive.
void parse_statement(MlnState& st, const ParseContext& pc, const std::string& text,
                     StatementRange r) {
  const char* first = text.data() + r.begin;
  const char* last = text.data() + r.end;
  ast::Statement s;
  if (detail::parse_domain(pc, first, last, s.domain)) {
    s.kind = ast::Statement::Kind::Domain;
    st.out.statements.push_back(std::move(s));
    return;
  }
  if (detail::parse_function_decl(pc, first, last, s.function) &&
      !is_quantifier_word(s.function.return_type)) {
    s.kind = ast::Statement::Kind::Function;
    st.out.statements.push_back(std::move(s));
    return;
  }
  if (detail::parse_predicate_decl(pc, first, last, s.predicate) &&
      st.declared.count(s.predicate.name) == 0) {
    st.declared.insert(s.predicate.name);
    s.predicate.fuzzy = st.next_fuzzy.has_value();
    st.next_fuzzy.reset();
    s.kind = ast::Statement::Kind::Predicate;
    st.out.statements.push_back(std::move(s));
    return;
  }
  s.predicate = {};
  auto check_weight_paren = [&] {
    if (auto p = unclosed_weight_paren(text, r)) {
      const SourceLoc open = pc.loc(text.data() + p->second);
      throw SyntaxError(text.data() + p->first,
                        "expected ')' to close '(' of the weight opened at " +
                            std::to_string(open.line) + ":" + std::to_string(open.col) +
                            ", found '" + detail::token_at(text, p->first, r.end) + "'");
    }
  };
  if (st.next_fuzzy) {
    st.diags.error(*st.next_fuzzy, "'#fuzzy' must come right before a predicate declaration");
    st.next_fuzzy.reset();
  }
  bool is_formula = false;
  try {
    is_formula = detail::parse_formula_decl(pc, first, last, s.formula);
  } catch (const SyntaxError&) {
    check_weight_paren();
    throw;
  }
  if (is_formula) {
    s.formula.loc = pc.loc(first);  // the statement's first token (`@` of a Tuffy weight)
    s.formula.unique_variables = std::move(st.next_unique);
    st.next_unique.clear();
    s.formula.fixed = s.formula.fixed || st.next_fixed;
    st.next_fixed = false;
    s.kind = ast::Statement::Kind::Formula;
    st.out.statements.push_back(std::move(s));
    return;
  }
  check_weight_paren();
  const char* after_weight = nullptr;
  if (detail::parse_weight_prefix(pc, first, last, after_weight) && after_weight > first) {
    std::string w = std::string(first, after_weight);
    while (!w.empty() && std::isspace(static_cast<unsigned char>(w.back()))) w.pop_back();
    std::string next =
        detail::token_at(text, static_cast<std::size_t>(after_weight - text.data()), r.end);
    throw SyntaxError(after_weight, "expected a formula after the weight '" + w + "'" +
                                        (next.empty() ? "" : ", found '" + next + "'"));
  }
  if (std::string range = detail::number_out_of_range(text, r.begin, r.end); !range.empty()) {
    throw SyntaxError(first, "weight: " + range);
  }
  throw SyntaxError(first, "expected a declaration or a formula, found '" +
                               detail::token_at(text, r.begin, r.end) + "'");
}

/// `conf: clause`, `|x| clause <= n` and `[w] head :- body` (dialect_syntax.hpp): read in their
/// dialects, an error naming the dialect elsewhere. Throws SyntaxError like parse_statement.
void parse_dialect_statement(MlnState& st, const ParseContext& pc, const std::string& text,
                             const detail::DialectShape& shape) {
  using K = detail::DialectShape::Kind;
  const Dialect d = st.options.dialect;
  const char* at = text.data() + shape.at;
  if (shape.kind == K::WeightVariable && d != Dialect::Rockit && d != Dialect::Tuffy) {
    throw SyntaxError(at, "weight variables ('" + shape.weight_variable +
                              ":' weights of RockIt/Tuffy) need --dialect rockit or tuffy");
  }
  if (shape.kind == K::Cardinality && d != Dialect::Rockit) {
    throw SyntaxError(at, "cardinality constraints ('|x| ... <= n', RockIt) need --dialect rockit");
  }
  if (shape.kind == K::DefiniteClause && d != Dialect::Lomrf) {
    throw SyntaxError(at, "definite clauses (':-', LoMRF) need --dialect lomrf");
  }
  if (shape.kind == K::ProbabilityConstraint && d != Dialect::Pracmln) {
    throw SyntaxError(at,
                      "probability constraints ('P(F) = p', ProbCog/pracmln) need --dialect "
                      "pracmln");
  }
  auto parse_part = [&](StatementRange part, const char* what) {
    if (part.begin >= part.end) throw SyntaxError(at, std::string("expected ") + what);
    if (auto e = detail::check_mln_statement(text, part, d)) {
      throw SyntaxError(text.data() + e->offset, e->message);
    }
    ast::FormulaDecl out;
    const char* first = text.data() + part.begin;
    if (!detail::parse_formula_decl(pc, first, text.data() + part.end, out)) {
      throw SyntaxError(first, std::string("expected ") + what + ", found '" +
                                   detail::token_at(text, part.begin, part.end) + "'");
    }
    return out;
  };
  ast::Statement s;
  s.kind = ast::Statement::Kind::Formula;
  if (shape.kind == K::DefiniteClause) {
    auto result =
        detail::definite_clause(parse_part(shape.first, "the head of a definite clause"),
                                parse_part(shape.second, "the body of a definite clause"));
    if (!result.decl) {
      st.diags.error(result.error_loc, result.error);
      return;
    }
    s.formula = std::move(*result.decl);
  } else if (shape.kind == K::ProbabilityConstraint) {
    s.formula = parse_part(shape.first, "a formula in 'P(...)'");
    if (s.formula.has_weight || s.formula.hard) {
      throw SyntaxError(at,
                        "the formula of a probability constraint 'P(F) = p' takes no weight "
                        "and no '.'");
    }
    const char* p_at = text.data() + shape.second.begin;
    if (shape.probability_text.empty()) {
      throw SyntaxError(p_at, "expected a probability after 'P(...) =', found '" +
                                  detail::token_at(text, shape.second.begin, shape.second.end) +
                                  "'");
    }
    if (!(shape.probability >= 0.0 && shape.probability <= 1.0)) {
      throw SyntaxError(p_at, "probability " + shape.probability_text + " is not in [0, 1]");
    }
    s.formula.probability_constraint = true;
    s.formula.probability = shape.probability;
  } else {
    s.formula = parse_part(shape.first, "a clause");
    if (shape.kind == K::WeightVariable) {
      if (s.formula.has_weight || s.formula.hard) {
        throw SyntaxError(at, "a 'conf:' formula takes its weight from '" + shape.weight_variable +
                                  "': no other weight and no '.'");
      }
      s.formula.weight_variable = shape.weight_variable;
      s.formula.has_weight = true;
    } else if (auto error = detail::cardinality_formula(shape, s.formula)) {
      throw SyntaxError(at, *error);
    }
  }
  s.formula.loc = pc.loc(at);
  st.out.statements.push_back(std::move(s));
}

/// The offset of a top-level `:=` (outside quotes) in the statement, if any.
std::optional<std::size_t> definition_sign(const std::string& text, StatementRange r) {
  bool quoted = false;
  for (std::size_t i = r.begin; i + 1 < r.end; ++i) {
    if (text[i] == '"') quoted = !quoted;
    if (!quoted && text[i] == ':' && text[i + 1] == '=') return i;
  }
  return std::nullopt;
}

/// RockIt `name(x, y, z) := [x + y == z]`: a numeric predicate declaration (its expression is
/// checked here; engine/model evaluates it). The unbracketed form `name(x) := x > 1`, which
/// the corpus's older numeric files write, is read too.
void parse_numeric_definition(MlnState& st, const ParseContext& pc, const std::string& text,
                              StatementRange r, std::size_t sign) {
  const char* at = text.data() + sign;
  if (st.options.dialect != Dialect::Rockit) {
    throw SyntaxError(at, "numeric predicate definitions (':=', RockIt) need --dialect rockit");
  }
  std::size_t left_end = sign;
  while (left_end > r.begin && std::isspace(static_cast<unsigned char>(text[left_end - 1]))) {
    --left_end;
  }
  ast::Statement s;
  s.kind = ast::Statement::Kind::Predicate;
  if (!detail::parse_predicate_decl(pc, text.data() + r.begin, text.data() + left_end,
                                    s.predicate) ||
      s.predicate.args.empty()) {
    throw SyntaxError(text.data() + r.begin,
                      "expected 'name(x, y, ...)' before ':=' (a numeric predicate and the "
                      "variables of its expression)");
  }
  std::set<std::string> names;
  for (const ast::ArgDecl& a : s.predicate.args) {
    if (a.marker != ast::ArgDecl::Marker::None) {
      throw SyntaxError(text.data() + r.begin, "no '!' or '?' in a numeric predicate's arguments");
    }
    if (!names.insert(a.type).second) {
      throw SyntaxError(text.data() + r.begin,
                        "'" + a.type + "' names two arguments of '" + s.predicate.name + "'");
    }
  }
  std::size_t b = detail::skip_space(text, sign + 2, r.end);
  std::size_t e = r.end;
  if (b < e && text[b] == '[') {
    if (text[e - 1] != ']') {
      throw SyntaxError(text.data() + b,
                        "expected ']' to close the expression at the end of the "
                        "line");
    }
    ++b;
    --e;
  }
  if (detail::skip_space(text, b, e) >= e) {
    throw SyntaxError(text.data() + b, "expected an expression after ':='");
  }
  s.predicate.definition = text.substr(b, e - b);
  s.predicate.definition_loc = pc.loc(text.data() + b);
  numeric::ParseError error;
  auto expr = numeric::parse(s.predicate.definition, error);
  if (!expr) throw SyntaxError(text.data() + b + error.offset, error.message);
  for (const std::string& v : expr->variables) {
    if (names.count(v) == 0) {
      throw SyntaxError(text.data() + b, "'" + v + "' in the expression is not an argument of '" +
                                             s.predicate.name + "'");
    }
  }
  if (!expr->is_boolean()) {
    throw SyntaxError(text.data() + b,
                      "the expression of a numeric predicate must be a comparison or a Boolean "
                      "combination of comparisons ('==', '<', '&&', NOT(...), ...)");
  }
  if (!st.declared.insert(s.predicate.name).second) {
    throw SyntaxError(text.data() + r.begin,
                      "predicate '" + s.predicate.name + "' is already declared");
  }
  st.out.statements.push_back(std::move(s));
}

void parse_source(MlnState& st, std::uint32_t file, const fs::path& dir, int depth) {
  std::vector<detail::ScanError> scan_errors;
  const std::string text = detail::blank_comments(st.sources.text(file), scan_errors);
  for (const auto& e : scan_errors) st.diags.error(st.sources.locate(file, e.offset), e.message);

  std::vector<detail::PendingWarning> warnings;
  const std::vector<std::uint32_t> lines = detail::line_starts(text);
  ParseContext pc{text.data(), file, &st.sources, st.options.dialect, &warnings, lines};
  for (StatementRange r : detail::split_mln_statements(text)) {
    if (text[r.begin] == '#') {
      handle_directive(st, file, text, r, dir, depth);
      continue;
    }
    if (auto sign = definition_sign(text, r)) {
      try {
        parse_numeric_definition(st, pc, text, r, *sign);
      } catch (const SyntaxError& e) {
        st.diags.error(pc.loc(e.where), e.what());
      }
      continue;
    }
    const detail::DialectShape shape = detail::find_dialect_shape(text, r);
    if (shape.kind == detail::DialectShape::Kind::None) {
      if (auto e = detail::check_mln_statement(text, r, st.options.dialect)) {
        st.diags.error(st.sources.locate(file, e->offset), e->message);
        continue;
      }
    }
    warnings.clear();
    try {
      if (shape.kind != detail::DialectShape::Kind::None) {
        parse_dialect_statement(st, pc, text, shape);
      } else {
        parse_statement(st, pc, text, r);
      }
    } catch (const SyntaxError& e) {
      st.diags.error(pc.loc(e.where), e.what());
      continue;
    }
    std::set<SourceLoc> seen;
    for (const auto& w : warnings) {
      if (seen.insert(w.loc).second) st.diags.warning(w.name, w.loc, w.message);
    }
  }
}

}  // namespace

std::optional<ast::MlnFile> parse_mln_text(const std::string& name, std::string text,
                                           SourceManager& sources, Diagnostics& diags,
                                           const ParseOptions& options) {
  MlnState st{sources, diags, options, {}, {}, {}};
  std::uint32_t id = sources.add(name, std::move(text));
  st.include_stack.push_back(canonical_name(fs::path(name)));
  parse_source(st, id, fs::path(name).parent_path(), 0);
  if (options.dialect == Dialect::Lomrf) detail::complete_definitions(st.out);
  if (options.dialect == Dialect::Pracmln) {
    detail::apply_prac_grammar(st.out);
  } else if (auto v = detail::prac_variable_outside_pracmln(st.out)) {
    diags.error(v->first,
                "pracmln variable '?" + v->second + "' (PRAC grammar) needs --dialect pracmln");
  }
  return std::move(st.out);
}

std::optional<ast::MlnFile> parse_mln_file(const std::string& path, SourceManager& sources,
                                           Diagnostics& diags, const ParseOptions& options) {
  auto content = detail::read_whole_file(path);
  if (!content) return std::nullopt;
  return parse_mln_text(path, std::move(*content), sources, diags, options);
}

}  // namespace ksmc::grammar
