#include "format/layout.hpp"

#include <algorithm>

namespace ksmc::format::detail {

namespace {

constexpr std::size_t kContinuationIndent = 4;

bool is(std::string_view source, const Token& t, std::string_view s) { return t.text(source) == s; }

/// True when the word `v` at index i is the or-connective (not a predicate `v(x)` or an
/// argument named v).
bool is_or(std::string_view s, const std::vector<Token>& toks, std::size_t i) {
  if (toks[i].kind != Token::Kind::Word || !is(s, toks[i], "v")) return false;
  if (i == 0) return false;
  const Token& prev = toks[i - 1];
  if (is(s, prev, "(") || is(s, prev, ",")) return false;
  if (i + 1 < toks.size() && is(s, toks[i + 1], "(") && toks[i + 1].begin == toks[i].end) {
    return false;
  }
  return true;
}

bool is_binary(std::string_view s, const std::vector<Token>& toks, std::size_t i) {
  const Token& t = toks[i];
  if (t.kind != Token::Kind::Operator) return is_or(s, toks, i);
  const std::string_view x = t.text(s);
  return x == "^" || x == "=>" || x == "<=>" || x == "=" || x == "!=" || x == "=/=";
}

/// Spaces between tokens i-1 and i on one line (0 or 1).
std::size_t spacing(std::string_view s, const std::vector<Token>& toks, std::size_t i) {
  const Token& prev = toks[i - 1];
  const Token& next = toks[i];
  const bool had_space = next.begin > prev.end;
  const std::size_t keep = had_space ? 1 : 0;
  if (next.kind == Token::Kind::LineComment) return 1;
  if (next.kind == Token::Kind::BlockComment || prev.kind == Token::Kind::BlockComment) {
    return keep;
  }
  const std::string_view p = prev.text(s);
  const std::string_view n = next.text(s);
  if (n == ")" || n == "}" || n == ",") return 0;
  if (n == ".") return 0;  // the period of a hard formula or evidence line
  if (p == "(" || p == "{") return 0;
  if (p == ",") return 1;
  if (p == "!") return 0;
  if (is_binary(s, toks, i) || is_binary(s, toks, i - 1)) return 1;
  if (prev.kind != Token::Kind::Operator && next.kind != Token::Kind::Operator) return 1;
  return keep;
}

std::size_t count_newlines(std::string_view s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

/// A weighted statement's first line, for aligning: where the space after the weight goes in
/// the output, the weight's width, and its group (lines not separated by a blank line).
struct WeightSlot {
  std::size_t out_pos = 0;
  std::size_t width = 0;
  std::size_t group = 0;
};

}  // namespace

std::string layout(std::string_view s, const std::vector<Token>& toks,
                   const std::vector<StatementSpan>& statements) {
  const bool crlf = [&] {
    const std::size_t nl = s.find('\n');
    return nl != std::string_view::npos && nl > 0 && s[nl - 1] == '\r';
  }();
  const std::string_view eol = crlf ? "\r\n" : "\n";
  std::string out;
  out.reserve(s.size() + s.size() / 8);
  std::vector<WeightSlot> slots;
  std::size_t group = 0;
  std::size_t line_start = 0;  // output offset of the current line
  std::size_t st = 0;          // first statement that may contain the current token
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const Token& t = toks[i];
    while (st < statements.size() && statements[st].end <= t.begin) ++st;
    const StatementSpan* stmt =
        st < statements.size() && statements[st].begin <= t.begin ? &statements[st] : nullptr;
    const bool at_line_start =
        i == 0 || count_newlines(s.substr(toks[i - 1].end, t.begin - toks[i - 1].end)) > 0;
    if (i > 0 && at_line_start) {
      const std::size_t n = count_newlines(s.substr(toks[i - 1].end, t.begin - toks[i - 1].end));
      // Trailing white space of the previous line never reaches `out` (spaces are only written
      // before a token on the same line).
      out += eol;
      if (n >= 2) {
        out += eol;
        ++group;
      }
      line_start = out.size();
    }
    if (at_line_start) {
      if (stmt != nullptr && t.begin != stmt->begin) out.append(kContinuationIndent, ' ');
    } else {
      const bool weight_gap = stmt != nullptr && stmt->weight_end != 0 &&
                              toks[i - 1].end <= stmt->weight_end && t.begin >= stmt->weight_end;
      if (weight_gap) {
        slots.push_back(WeightSlot{out.size(), out.size() - line_start, group});
      }
      out.append(spacing(s, toks, i), ' ');
    }
    out += t.text(s);
  }
  if (!toks.empty()) out += eol;

  // Align: within a group, pad every weight to the widest.
  std::vector<std::size_t> widest(group + 1, 0);
  for (const WeightSlot& w : slots) widest[w.group] = std::max(widest[w.group], w.width);
  for (auto it = slots.rbegin(); it != slots.rend(); ++it) {
    out.insert(it->out_pos, widest[it->group] - it->width, ' ');
  }
  return out;
}

}  // namespace ksmc::format::detail
