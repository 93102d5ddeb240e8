#include "grammar/scan.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ksmc::grammar::detail {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f'; }
bool is_ident_char(char c) {
  auto u = static_cast<unsigned char>(c);
  return std::isalnum(u) != 0 || c == '_' || u >= 0x80;
}
bool is_op_char(char c) {
  switch (c) {
    case '^':
    case '=':
    case '<':
    case '>':
    case '!':
    case '/':
    case '*':
    case '+':
    case '-':
    case '@':
    case '.':
      return true;
    default:
      return false;
  }
}

/// Per-line facts used by the statement splitter.
struct LineInfo {
  std::size_t begin = 0;  // first byte of the line
  std::size_t end = 0;    // one past the last byte (newline excluded)
  bool blank = true;
  int depth_delta = 0;
  bool ends_with_connective = false;
  bool starts_with_connective = false;
  std::size_t first = 0;  // first non-space byte
  std::size_t last = 0;   // one past the last non-space byte
};

std::vector<LineInfo> line_infos(std::string_view s, bool with_connectives) {
  std::vector<LineInfo> lines;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t nl = s.find('\n', pos);
    if (nl == std::string_view::npos) nl = s.size();
    LineInfo li;
    li.begin = pos;
    li.end = nl;
    std::size_t a = pos, b = nl;
    while (a < b && is_space(s[a])) ++a;
    while (b > a && is_space(s[b - 1])) --b;
    li.first = a;
    li.last = b;
    li.blank = a == b;
    bool quoted = false;
    for (std::size_t i = a; i < b; ++i) {
      char c = s[i];
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      // .mln statements continue inside parentheses and braces, .db lines only inside braces
      // (a domain declaration over several lines): an unclosed '(' in evidence stays local.
      if (c == '{' || (c == '(' && with_connectives)) ++li.depth_delta;
      if (c == '}' || (c == ')' && with_connectives)) --li.depth_delta;
    }
    if (!li.blank && with_connectives) {
      std::string_view t = s.substr(a, b - a);
      li.ends_with_connective = t.back() == '^' ||
                                (t.size() >= 2 && t.substr(t.size() - 2) == "=>") ||
                                (t.back() == 'v' && (t.size() == 1 || is_space(t[t.size() - 2])));
      li.starts_with_connective =
          t.front() == '^' || t.substr(0, 2) == "=>" || t.substr(0, 3) == "<=>";
    }
    lines.push_back(li);
    if (nl == s.size()) break;
    pos = nl + 1;
  }
  return lines;
}

std::vector<StatementRange> split(std::string_view s, bool with_connectives) {
  std::vector<LineInfo> lines = line_infos(s, with_connectives);
  std::vector<StatementRange> out;
  out.reserve(lines.size());  // at most one statement a line (a .db: nearly always one)
  std::size_t n = lines.size();
  std::size_t i = 0;
  while (i < n) {
    if (lines[i].blank) {
      ++i;
      continue;
    }
    std::size_t j = i;
    int depth = lines[i].depth_delta;
    while (true) {
      std::size_t k = j + 1;
      while (k < n && lines[k].blank) ++k;
      if (k >= n) break;
      bool join = lines[j].ends_with_connective || lines[k].starts_with_connective ||
                  (depth > 0 && k == j + 1);
      if (!join) break;
      j = k;
      depth += lines[j].depth_delta;
    }
    out.push_back(StatementRange{lines[i].first, lines[j].last});
    i = j + 1;
  }
  return out;
}

std::string describe_char(char c) {
  auto u = static_cast<unsigned char>(c);
  if (std::isprint(u) != 0) return std::string("'") + c + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(u));
  return buf;
}

/// Finds the closing quote of the string opening at `i` on the same line.
std::optional<std::size_t> closing_quote(std::string_view s, std::size_t i, std::size_t end) {
  for (std::size_t k = i + 1; k < end; ++k) {
    if (s[k] == '\n') return std::nullopt;
    if (s[k] == '"') return k;
  }
  return std::nullopt;
}

std::size_t ident_end(std::string_view s, std::size_t i, std::size_t end) {
  while (i < end && is_ident_char(s[i])) ++i;
  return i;
}

/// The rest of an identifier: apostrophes (`Kellogg's`), and '!', '.', '-' followed by an
/// identifier character (`ja!_`, `Voll-_Milch_`) belong to it, as in the grammar's id_tail.
std::size_t ident_tail(std::string_view s, std::size_t k, std::size_t end) {
  while (k < end && (is_ident_char(s[k]) || s[k] == '\'' ||
                     ((s[k] == '!' || s[k] == '.' || s[k] == '-') && k + 1 < end &&
                      is_ident_char(s[k + 1])))) {
    ++k;
  }
  return k;
}

}  // namespace

bool has_comment_or_bom(std::string_view text) {
  for (std::size_t i = text.find_first_of("/\xEF"); i != std::string_view::npos;
       i = text.find_first_of("/\xEF", i + 1)) {
    if (text[i] == '\xEF') return true;
    if (i + 1 < text.size() && (text[i + 1] == '/' || text[i + 1] == '*')) return true;
  }
  return false;
}

std::string blank_comments(std::string_view text, std::vector<ScanError>& errors) {
  std::string out(text);
  bool quoted = false;
  std::size_t i = 0;
  while (i < out.size()) {
    char c = out[i];
    if (c == '\n') {
      quoted = false;
      ++i;
      continue;
    }
    if (c == '"') quoted = !quoted;
    // A UTF-8 byte order mark (U+FEFF) outside a string is white space, wherever it is (a
    // fuzzer finding: one inside the file became part of the next identifier).
    if (!quoted && c == '\xEF' && out.compare(i, 3, "\xEF\xBB\xBF") == 0) {
      out.replace(i, 3, "   ");
      i += 3;
      continue;
    }
    if (!quoted && c == '/' && i + 1 < out.size() && out[i + 1] == '/') {
      while (i < out.size() && out[i] != '\n') out[i++] = ' ';
      continue;
    }
    if (!quoted && c == '/' && i + 1 < out.size() && out[i + 1] == '*') {
      std::size_t close = out.find("*/", i + 2);
      if (close == std::string::npos) {
        errors.push_back({i, "unterminated comment: '/*' has no matching '*/'"});
        close = out.size();
      } else {
        close += 2;
      }
      for (std::size_t k = i; k < close && k < out.size(); ++k) {
        if (out[k] != '\n') out[k] = ' ';
      }
      i = close;
      continue;
    }
    ++i;
  }
  return out;
}

std::vector<StatementRange> split_mln_statements(std::string_view blanked) {
  return split(blanked, true);
}

std::vector<StatementRange> split_db_statements(std::string_view blanked) {
  return split(blanked, false);
}

std::optional<std::string> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

std::size_t skip_space(std::string_view text, std::size_t pos, std::size_t end) {
  while (pos < end && is_space(text[pos])) ++pos;
  return pos;
}

std::optional<ScanError> check_mln_statement(std::string_view s, StatementRange r,
                                             Dialect dialect) {
  const std::size_t b = r.begin, e = r.end;
  // Statement-level shapes first: `conf: ...`, `count(...) = n`, `P(F) = p`.
  std::size_t id_end = ident_end(s, b, e);
  if (id_end > b) {
    std::string_view first(s.substr(b, id_end - b));
    std::size_t after = skip_space(s, id_end, e);
    if (after < e && s[after] == ':' &&
        (after + 1 >= e || (s[after + 1] != '-' && s[after + 1] != '='))) {
      return ScanError{b, "weight variables ('" + std::string(first) +
                              ":' weights of RockIt/Tuffy) need --dialect rockit or tuffy"};
    }
    if (after < e && s[after] == '(' && (first == "count" || first == "P")) {
      std::size_t depth = 0, k = after;
      for (; k < e; ++k) {
        if (s[k] == '(') ++depth;
        if (s[k] == ')' && --depth == 0) break;
      }
      std::size_t next = skip_space(s, k + 1, e);
      if (k < e && next < e && s[next] == '=' && (next + 1 >= e || s[next + 1] != '>')) {
        return ScanError{b, first == "P" ? "probability constraints ('P(F) = p', pracmln/ProbCog) "
                                           "are not supported yet"
                                         : "count constraints ('count(...) = n', ProbCog) are "
                                           "not supported yet"};
      }
    }
  }
  const char* internal =
      "Alchemy internal predicates and comparisons ('<', '<=', '>', '>=') are not supported yet";
  for (std::size_t i = b; i < e; ++i) {
    char c = s[i];
    if (is_space(c)) continue;
    if (is_ident_char(c)) {
      std::size_t k = ident_end(s, i, e);
      std::string_view word = s.substr(i, k - i);
      bool call = skip_space(s, k, e) < e && s[skip_space(s, k, e)] == '(';
      if (call && word == "float") {
        // pracmln writes Python: `float('inf')` (and `float('-inf')`) is an infinite weight;
        // other Python expressions are not read.
        std::size_t open = skip_space(s, k, e);
        std::size_t close = s.find(')', open);
        if (close != std::string_view::npos && close < e) {
          std::string arg;
          for (std::size_t q = open + 1; q < close; ++q) {
            if (!is_space(s[q])) arg += s[q];
          }
          if (arg == "'inf'" || arg == "\"inf\"" || arg == "'-inf'" || arg == "\"-inf\"" ||
              arg == "'+inf'" || arg == "\"+inf\"") {
            i = close;
            continue;
          }
        }
        return ScanError{i,
                         "Python expressions in weights ('float(...)', pracmln) are not "
                         "supported yet (only float('inf') and float('-inf') are read)"};
      }
      k = ident_tail(s, k, e);
      i = k - 1;
      continue;
    }
    switch (c) {
      case '"': {
        auto q = closing_quote(s, i, e);
        if (!q) return ScanError{i, "unterminated string constant: missing closing '\"'"};
        i = *q;
        continue;
      }
      case '$':
        return ScanError{i, "weight variables ('$name', ProbCog) are not supported yet"};
      case ':':
        if (i + 1 < e && s[i + 1] == '-') {
          return ScanError{i, "definite clauses (':-', LoMRF) need --dialect lomrf"};
        }
        if (i + 1 < e && s[i + 1] == '=') {
          return ScanError{i, dialect == Dialect::Rockit
                                  ? "a numeric predicate definition 'name(x, ...) := [expression]' "
                                    "must be a line of its own"
                                  : "numeric predicate definitions (':=', RockIt) need --dialect "
                                    "rockit"};
        }
        return ScanError{i, "unknown character ':'"};
      case '[': {
        if (dialect != Dialect::Rockit) {
          return ScanError{i, "arithmetic terms ('[x+1]', RockIt) need --dialect rockit"};
        }
        // RockIt: the expression runs to the first ']' (engine/model reads it).
        std::size_t close = i + 1;
        while (close < e && s[close] != ']' && s[close] != '\n') ++close;
        if (close >= e || s[close] != ']') {
          return ScanError{i, "unterminated arithmetic term: missing ']'"};
        }
        i = close;
        continue;
      }
      case ']':
        return ScanError{i, "']' without '['"};
      case '|': {
        // `|x| F <= n` (RockIt) counts the true groundings of F over x; elsewhere a '|' is
        // most likely meant as "or".
        std::size_t k = skip_space(s, i + 1, e);
        std::size_t w = k < e && is_ident_char(s[k]) ? ident_end(s, k, e) : k;
        if (w > k && skip_space(s, w, e) < e && s[skip_space(s, w, e)] == '|') {
          return ScanError{i,
                           "cardinality constraints ('|x| F <= n', RockIt) are not supported "
                           "yet; for n = 1 write the hard formula 'F ^ F2 => x = x2.', where "
                           "F2 is F with x renamed to a new variable x2"};
        }
        return ScanError{i,
                         "'|' between literals is not supported yet; write 'v' for a disjunction"};
      }
      case '+':
      case '-':
        if (i + 1 < e && s[i + 1] == c) {
          if (dialect == Dialect::Lomrf) {
            ++i;
            continue;
          }
          return ScanError{i, "successor terms ('t++', 't--', LoMRF) need --dialect lomrf"};
        }
        continue;
      case '<':
        if (s.substr(i, 3) == "<=>") {
          i += 2;
          continue;
        }
        return ScanError{i, internal};
      case '>':
        if (i > b && s[i - 1] == '=') continue;
        if (i >= b + 2 && s[i - 1] == '>' && s[i - 2] == '=') {
          return ScanError{i - 2, "'=>>' is not an operator; write '=>' for an implication"};
        }
        return ScanError{i, internal};
      case '=':
        if (i + 1 < e && s[i + 1] == '=') return ScanError{i, internal};
        continue;
      case '#':
        return ScanError{i, "'#' directives must start a line"};
      case '(':
      case ')':
      case ',':
      case '!':
      case '?':
      case '^':
      case '{':
      case '}':
      case '.':
      case '*':
      case '/':
      case '@':
        continue;
      default:
        return ScanError{i, "unknown character " + describe_char(c)};
    }
  }
  return std::nullopt;
}

std::optional<ScanError> check_db_statement(std::string_view s, StatementRange r) {
  for (std::size_t i = r.begin; i < r.end; ++i) {
    char c = s[i];
    if (is_space(c)) continue;
    if (is_ident_char(c)) {
      std::size_t k = ident_tail(s, ident_end(s, i, r.end), r.end);
      i = k - 1;
      continue;
    }
    switch (c) {
      case '"': {
        auto q = closing_quote(s, i, r.end);
        if (!q) return ScanError{i, "unterminated string constant: missing closing '\"'"};
        i = *q;
        continue;
      }
      case '(':
      case ')':
      case ',':
      case '!':
      case '?':
      case '=':
      case '{':
      case '}':
      case '.':
      case '-':
      case '+':
        continue;
      default:
        return ScanError{i, "unknown character " + describe_char(c)};
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> find_open_paren(std::string_view text, std::size_t begin,
                                           std::size_t pos, char open, char close) {
  std::vector<std::size_t> stack;
  bool quoted = false;
  for (std::size_t i = begin; i < pos && i < text.size(); ++i) {
    char c = text[i];
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == open) stack.push_back(i);
    if (c == close && !stack.empty()) stack.pop_back();
  }
  if (stack.empty()) return std::nullopt;
  return stack.back();
}

std::string previous_token(std::string_view text, std::size_t begin, std::size_t pos) {
  std::size_t p = pos;
  while (p > begin && is_space(text[p - 1])) --p;
  if (p == begin) return {};
  std::size_t q = p;
  char c = text[p - 1];
  if (is_ident_char(c)) {
    while (q > begin && is_ident_char(text[q - 1])) --q;
  } else if (is_op_char(c)) {
    while (q > begin && is_op_char(text[q - 1])) --q;
  } else {
    --q;
  }
  return std::string(text.substr(q, p - q));
}

std::string number_out_of_range(std::string_view text, std::size_t pos, std::size_t end) {
  const std::size_t p = skip_space(text, pos, end);
  std::size_t q = p;
  while (q < end && (std::isalnum(static_cast<unsigned char>(text[q])) != 0 ||
                     std::string_view(".+-").find(text[q]) != std::string_view::npos)) {
    ++q;
  }
  const std::string token(text.substr(p, q - p));
  if (token.empty()) return {};
  errno = 0;
  char* stop = nullptr;
  const double v = std::strtod(token.c_str(), &stop);
  if (stop != token.c_str() + token.size() || errno != ERANGE || std::abs(v) < 1) return {};
  return "the number '" + token + "' is out of the range of a double (at most about 1.8e308)";
}

std::string token_at(std::string_view text, std::size_t pos, std::size_t end) {
  std::size_t p = skip_space(text, pos, end);
  if (p >= end) return {};
  std::size_t q = p;
  char c = text[p];
  if (is_ident_char(c)) {
    q = ident_end(text, p, end);
  } else if (c == '"') {
    auto close = closing_quote(text, p, end);
    q = close ? *close + 1 : end;
  } else if (is_op_char(c)) {
    while (q < end && is_op_char(text[q])) ++q;
  } else {
    ++q;
  }
  return std::string(text.substr(p, q - p));
}

}  // namespace ksmc::grammar::detail
