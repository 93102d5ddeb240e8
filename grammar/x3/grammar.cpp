// The one translation unit that instantiates the X3 rules (grammar_def.hpp) and turns X3's
// expectation failures into located messages in words.

#include "grammar/x3/grammar.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <string_view>

#include "grammar/scan.hpp"
#include "grammar/x3/grammar_def.hpp"

namespace ksmc::grammar::detail {

namespace x3g {

bool is_variable_name(const std::string& s) { return !s.empty() && s[0] >= 'a' && s[0] <= 'z'; }

ast::Formula build_chain(const ParseContext& pc, ast::Formula first,
                         std::vector<ChainStep>& steps) {
  if (steps.empty()) return first;
  bool has_and = false, has_or = false;
  for (const ChainStep& s : steps) (s.op == '^' ? has_and : has_or) = true;
  // The loose operator separates groups of operands joined by the tight one.
  const bool alchemy = pc.dialect != Dialect::Pracmln;
  const char loose = alchemy ? 'v' : '^';
  const auto tight_kind = alchemy ? ast::Formula::Kind::And : ast::Formula::Kind::Or;
  const auto loose_kind = alchemy ? ast::Formula::Kind::Or : ast::Formula::Kind::And;
  const SourceLoc loc = first.loc;

  auto join = [](ast::Formula::Kind kind, std::vector<ast::Formula> parts) {
    if (parts.size() == 1) return std::move(parts.front());
    ast::Formula f;
    f.kind = kind;
    f.loc = parts.front().loc;
    f.children = std::move(parts);
    return f;
  };
  std::vector<std::vector<ast::Formula>> groups(1);
  groups.back().push_back(std::move(first));
  for (ChainStep& s : steps) {
    if (s.op == loose) groups.emplace_back();
    groups.back().push_back(std::move(s.operand));
  }
  std::vector<ast::Formula> joined;
  joined.reserve(groups.size());
  for (auto& g : groups) joined.push_back(join(tight_kind, std::move(g)));
  ast::Formula result = join(loose_kind, std::move(joined));

  if (has_and && has_or && pc.warnings != nullptr) {
    pc.warnings->push_back(PendingWarning{
        "mixed-and-or", loc,
        std::string("'^' and 'v' are mixed without parentheses; Alchemy reads 'a ^ b v c' as "
                    "'(a ^ b) v c' but pracmln as 'a ^ (b v c)'; read here as ") +
            (alchemy ? "Alchemy" : "pracmln") + " does (add parentheses to make it clear)"});
  }
  return result;
}

}  // namespace x3g

namespace {

namespace x3 = boost::spirit::x3;

/// Words for an X3 expectation failure: which = the name of the rule that was expected.
std::string describe(const ParseContext& pc, const char* first, const char* last, const char* where,
                     const std::string& which) {
  std::string_view text(pc.base, static_cast<std::size_t>(last - pc.base));
  auto b = static_cast<std::size_t>(first - pc.base);
  auto w = static_cast<std::size_t>(where - pc.base);
  std::string prev = previous_token(text, b, w);
  std::string next = token_at(text, w, text.size());
  auto at = [&](std::size_t off) {
    SourceLoc l = pc.loc(pc.base + off);
    return std::to_string(l.line) + ":" + std::to_string(l.col);
  };
  if (which == "')'" || which == "'}'") {
    char open = which == "')'" ? '(' : '{';
    char close = which == "')'" ? ')' : '}';
    std::string msg = "expected " + which;
    if (auto o = find_open_paren(text, b, w, open, close)) {
      msg += " to close '" + std::string(1, open) + "' opened at " + at(*o);
    }
    if (!next.empty()) msg += ", found '" + next + "'";
    return msg;
  }
  if (which == "the end of the formula") {
    return "unexpected '" + next +
           "' after the formula; expected '^', 'v', '=>', '<=>', '.' or the end of the line";
  }
  if (which == "the end of the line") return "unexpected '" + next + "' after the atom";
  if (which == "the end of the query item") {
    return "unexpected '" + next + "' after the query item; expected ',' or the end of the line";
  }
  // Every expectation point names a rule; an unnamed one would print a mangled type.
  std::string msg = "expected " + (which.find("boost") == std::string::npos ? which : "more");
  if (!prev.empty()) msg += " after '" + prev + "'";
  if (!next.empty()) msg += ", found '" + next + "'";
  return msg;
}

/// Runs one rule over [first, last) with the ParseContext attached; converts expectation
/// failures into SyntaxError. Returns true only when the whole range was consumed.
template <typename Rule, typename Attr>
bool run(const ParseContext& pc, const char* first, const char* last, Rule const& rule, Attr& out) {
  const char* it = first;
  try {
    auto const parser = x3::with<x3g::parse_context_tag>(std::cref(pc))[rule];
    bool ok = x3::phrase_parse(it, last, parser, x3g::skipper, out);
    if (!ok) return false;
    while (it != last && (*it == ' ' || *it == '\t' || *it == '\r' || *it == '\n')) ++it;
    return it == last;
  } catch (const x3::expectation_failure<const char*>& e) {
    // X3 reports the position before white space is skipped; point at the token itself.
    const char* where = e.where();
    while (where != last && (*where == ' ' || *where == '\t' || *where == '\r' || *where == '\n'))
      ++where;
    throw SyntaxError(where, describe(pc, first, last, where, e.which()));
  }
}

}  // namespace

std::vector<std::uint32_t> line_starts(std::string_view text) {
  if (text.size() >= std::numeric_limits<std::uint32_t>::max()) return {};
  std::vector<std::uint32_t> out{0};
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') out.push_back(static_cast<std::uint32_t>(i + 1));
  }
  return out;
}

bool parse_domain(const ParseContext& ctx, const char* first, const char* last,
                  ast::DomainDecl& out) {
  return run(ctx, first, last, x3g::domain, out);
}

bool parse_function_decl(const ParseContext& ctx, const char* first, const char* last,
                         ast::FunctionDecl& out) {
  return run(ctx, first, last, x3g::function_decl, out);
}

bool parse_predicate_decl(const ParseContext& ctx, const char* first, const char* last,
                          ast::PredicateDecl& out) {
  return run(ctx, first, last, x3g::predicate_decl, out);
}

bool parse_formula_decl(const ParseContext& ctx, const char* first, const char* last,
                        ast::FormulaDecl& out) {
  return run(ctx, first, last, x3g::formula_decl, out);
}

bool parse_weight_prefix(const ParseContext& ctx, const char* first, const char* last,
                         const char*& end) {
  const char* it = first;
  ast::Expr e;
  try {
    auto const parser =
        x3::with<x3g::parse_context_tag>(std::cref(ctx))[-x3::lit('@') >> x3g::expr];
    if (!x3::phrase_parse(it, last, parser, x3g::skipper, e)) return false;
  } catch (const x3::expectation_failure<const char*>&) {
    return false;
  }
  end = it;
  return true;
}

bool parse_db_line(const ParseContext& ctx, const char* first, const char* last, DbLine& out) {
  out = DbLine{};
  // Domains and mappings both need a '=' before any point where they could report an error, so
  // a line without one (nearly every line of a large .db) goes straight to the evidence rule.
  if (std::find(first, last, '=') != last) {
    if (run(ctx, first, last, x3g::domain, out.domain)) {
      out.kind = DbLine::Kind::Domain;
      return true;
    }
    out.kind = DbLine::Kind::Atom;
    if (run(ctx, first, last, x3g::mapping, out.atom)) return true;
  }
  out.kind = DbLine::Kind::Atom;
  return run(ctx, first, last, x3g::evidence, out.atom);
}

bool parse_query_items(const ParseContext& ctx, const char* first, const char* last,
                       std::vector<ast::QueryItem>& out) {
  return run(ctx, first, last, x3g::query_list, out);
}

}  // namespace ksmc::grammar::detail
