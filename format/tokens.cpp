#include "format/tokens.hpp"

#include <array>
#include <cctype>

namespace ksmc::format {

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
bool is_ident_char(char c) {
  auto u = static_cast<unsigned char>(c);
  return std::isalnum(u) != 0 || c == '_' || u >= 0x80;
}

/// End of the identifier starting at i: identifier characters, then the grammar's id_tail
/// (apostrophes, and '!', '.', '-' followed by an identifier character).
std::size_t word_end(std::string_view s, std::size_t i) {
  while (i < s.size() && (is_ident_char(s[i]) || s[i] == '\'' ||
                          ((s[i] == '!' || s[i] == '.' || s[i] == '-') && i + 1 < s.size() &&
                           is_ident_char(s[i + 1])))) {
    ++i;
  }
  return i;
}

std::size_t operator_end(std::string_view s, std::size_t i) {
  static constexpr std::array<std::string_view, 5> kLong = {"<=>", "=/=", "...", "=>", "!="};
  for (std::string_view op : kLong) {
    if (s.substr(i, op.size()) == op) return i + op.size();
  }
  if (s[i] == '-' && s.substr(i, 3) == "---") {
    std::size_t k = i;
    while (k < s.size() && s[k] == '-') ++k;
    return k;
  }
  return i + 1;
}

}  // namespace

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (is_space(c)) {
      ++i;
      continue;
    }
    // A UTF-8 byte order mark is white space (as grammar/scan.cpp's blank_comments treats it).
    if (s.compare(i, 3, "\xEF\xBB\xBF") == 0) {
      i += 3;
      continue;
    }
    Token t;
    t.begin = i;
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      t.kind = Token::Kind::LineComment;
      std::size_t k = s.find('\n', i);
      if (k == std::string_view::npos) k = s.size();
      while (k > i && is_space(s[k - 1])) --k;
      t.end = k;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      t.kind = Token::Kind::BlockComment;
      std::size_t k = s.find("*/", i + 2);
      t.end = k == std::string_view::npos ? s.size() : k + 2;
    } else if (c == '"') {
      t.kind = Token::Kind::String;
      std::size_t k = i + 1;
      while (k < s.size() && s[k] != '"' && s[k] != '\n') ++k;
      t.end = k < s.size() && s[k] == '"' ? k + 1 : k;
    } else if (is_ident_char(c)) {
      t.kind = Token::Kind::Word;
      t.end = word_end(s, i);
    } else {
      t.kind = Token::Kind::Operator;
      t.end = operator_end(s, i);
    }
    out.push_back(t);
    i = t.end;
  }
  return out;
}

}  // namespace ksmc::format
