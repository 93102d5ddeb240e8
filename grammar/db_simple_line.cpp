#include "grammar/db_simple_line.hpp"

namespace ksmc::grammar::detail {

namespace {

// The character classes of the grammar's `ident` (grammar/x3/grammar_def.hpp: id_start,
// id_char, id_tail) and its skipper (grammar/x3/config.hpp).
bool is_skipper_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
bool is_high(char c) { return static_cast<unsigned char>(c) >= 0x80; }
bool is_id_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || is_high(c);
}
bool is_id_char(char c) { return is_id_start(c) || (c >= '0' && c <= '9'); }

const char* skip_blank(const char* p, const char* last) {
  while (p != last && is_skipper_space(*p)) ++p;
  return p;
}

/// End of the identifier starting at p (p must be an id_start character).
const char* id_end(const char* p, const char* last) {
  ++p;
  while (p != last) {
    const char c = *p;
    if (is_id_char(c) || c == '\'') {
      ++p;
    } else if ((c == '!' || c == '.' || c == '-') && p + 1 != last && is_id_char(p[1])) {
      ++p;
    } else {
      break;
    }
  }
  return p;
}

}  // namespace

bool parse_simple_evidence(const ParseContext& ctx, const char* first, const char* last,
                           ast::EvidenceAtom& out) {
  const char* p = skip_blank(first, last);
  if (p == last) return false;
  const char* start = p;
  out.truth = ast::EvidenceAtom::Truth::True;
  if (*p == '!' || *p == '?') {
    out.truth = *p == '!' ? ast::EvidenceAtom::Truth::False : ast::EvidenceAtom::Truth::Unknown;
    p = skip_blank(p + 1, last);
  }
  if (p == last || !is_id_start(*p)) return false;
  const char* name_end = id_end(p, last);
  out.predicate.assign(p, name_end);
  p = skip_blank(name_end, last);
  if (p == last || *p != '(') return false;
  out.args.clear();
  for (;;) {
    p = skip_blank(p + 1, last);
    if (p == last || !is_id_start(*p)) return false;
    const char* end = id_end(p, last);
    ast::Term& t = out.args.emplace_back();
    t.kind = ast::Term::Kind::Constant;
    t.name.assign(p, end);
    t.loc = ctx.loc(p);
    p = skip_blank(end, last);
    if (p == last) return false;
    if (*p == ')') break;
    if (*p != ',') return false;
  }
  p = skip_blank(p + 1, last);
  if (p != last && *p == '.') p = skip_blank(p + 1, last);
  if (p != last) return false;
  out.soft = false;
  out.probability = 1.0;
  out.is_function = false;
  out.loc = ctx.loc(start);
  return true;
}

}  // namespace ksmc::grammar::detail
