// Dialect names and detection (see dialect.hpp). Detection looks at each line of the text with
// comments blanked; the first construct of the highest-priority dialect found decides.

#include "grammar/dialect.hpp"

#include <array>
#include <cctype>
#include <vector>

#include "grammar/scan.hpp"

namespace ksmc::grammar {

namespace {

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

std::size_t skip_blank(std::string_view s, std::size_t i) {
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
  return i;
}

std::size_t ident_end(std::string_view s, std::size_t i) {
  while (i < s.size() && ident_char(s[i])) ++i;
  return i;
}

/// `*name(a, b, ...)` alone on the line, every argument a bare identifier: Tuffy's (and RockIt's)
/// closed-world predicate declaration.
bool closed_world_declaration(std::string_view line) {
  std::size_t i = skip_blank(line, 0);
  if (i >= line.size() || line[i] != '*') return false;
  i = skip_blank(line, i + 1);
  std::size_t e = ident_end(line, i);
  if (e == i) return false;
  i = skip_blank(line, e);
  if (i >= line.size() || line[i] != '(') return false;
  ++i;
  while (true) {
    i = skip_blank(line, i);
    e = ident_end(line, i);
    if (e == i) return false;
    i = skip_blank(line, e);
    if (i < line.size() && line[i] == ',') {
      ++i;
      continue;
    }
    if (i < line.size() && line[i] == ')') break;
    return false;
  }
  return skip_blank(line, i + 1) == line.size();
}

struct Found {
  std::optional<DialectEvidence> rockit, tuffy, rockit_weak, lomrf, pracmln;
};

void note(std::optional<DialectEvidence>& slot, Dialect d, std::size_t offset, std::string what) {
  if (!slot) slot = DialectEvidence{d, offset, std::move(what)};
}

void scan_line(std::string_view line, std::size_t base, Found& f) {
  const std::size_t first = skip_blank(line, 0);
  if (first >= line.size()) return;
  if (line[first] == '|') {
    note(f.rockit, Dialect::Rockit, base + first, "a cardinality constraint '|x| ... <= n'");
  }
  if (closed_world_declaration(line)) {
    note(f.tuffy, Dialect::Tuffy, base + first, "a closed-world declaration '*pred(...)'");
  }
  if (line[first] == '#') {
    std::size_t e = ident_end(line, first + 1);
    std::string_view word = line.substr(first + 1, e - first - 1);
    if (word == "unique" || word == "fixweight" || word == "fuzzy") {
      note(f.pracmln, Dialect::Pracmln, base + first, "'#" + std::string(word) + "'");
    }
    return;
  }
  // `name:` starting the line (not `:-`): a weight variable.
  if (std::size_t e = ident_end(line, first); e > first) {
    std::size_t c = skip_blank(line, e);
    if (c < line.size() && line[c] == ':' && (c + 1 >= line.size() || line[c + 1] != '-')) {
      note(f.rockit_weak, Dialect::Rockit, base + first, "a weight variable 'name:'");
    }
  }
  bool quoted = false;
  for (std::size_t i = first; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    const std::string_view rest = line.substr(i);
    if (ident_char(c) && (i == 0 || !ident_char(line[i - 1]))) {
      std::size_t e = ident_end(line, i);
      std::string_view word = line.substr(i, e - i);
      std::size_t after = skip_blank(line, e);
      const bool call = after < line.size() && line[after] == '(';
      if (word == "float_") {
        note(f.rockit, Dialect::Rockit, base + i, "the argument type 'float_'");
      } else if (call && word == "domSize") {
        note(f.pracmln, Dialect::Pracmln, base + i, "'" + std::string(word) + "(...)'");
      } else if (call && word == "P" && i == first) {
        std::size_t depth = 0, k = after;
        for (; k < line.size(); ++k) {
          if (line[k] == '(') ++depth;
          if (line[k] == ')' && --depth == 0) break;
        }
        std::size_t next = skip_blank(line, k + 1);
        if (k < line.size() && next < line.size() && line[next] == '=' &&
            (next + 1 >= line.size() || line[next + 1] != '>')) {
          note(f.pracmln, Dialect::Pracmln, base + i, "a probability constraint 'P(F) = p'");
        }
      }
      if (line.substr(e, 2) == "++" || line.substr(e, 2) == "--") {
        note(f.lomrf, Dialect::Lomrf, base + e,
             "a successor term '" + std::string(word) + std::string(line.substr(e, 2)) + "'");
      }
      i = e - 1;
      continue;
    }
    if (rest.substr(0, 2) == ":=") {
      note(f.rockit, Dialect::Rockit, base + i, "a numeric predicate ':='");
    } else if (c == '[' && i > first) {
      // `[x+1]` as a term: after '(' or ','.
      std::size_t p = i;
      while (p > first && (line[p - 1] == ' ' || line[p - 1] == '\t')) --p;
      if (line[p - 1] == '(' || line[p - 1] == ',') {
        note(f.rockit, Dialect::Rockit, base + i, "an arithmetic term '[...]'");
      }
    } else if (rest.substr(0, 2) == ":-") {
      note(f.lomrf, Dialect::Lomrf, base + i, "a definite clause ':-'");
    } else if (c == '$' && i + 1 < line.size() && ident_char(line[i + 1])) {
      note(f.pracmln, Dialect::Pracmln, base + i, "a weight variable '$name'");
    } else if (c == '?' && i + 1 < line.size() &&
               std::islower(static_cast<unsigned char>(line[i + 1])) && i > first) {
      // `?x` as a term: after '(' or ',' (a declaration's `type?` marker is after a name).
      std::size_t p = i;
      while (p > first && (line[p - 1] == ' ' || line[p - 1] == '\t')) --p;
      if (line[p - 1] == '(' || line[p - 1] == ',' || line[p - 1] == '+') {
        note(f.pracmln, Dialect::Pracmln, base + i, "a variable '?x'");
      }
    }
  }
}

}  // namespace

std::string dialect_name(Dialect d) {
  switch (d) {
    case Dialect::Alchemy:
      return "alchemy";
    case Dialect::Pracmln:
      return "pracmln";
    case Dialect::Tuffy:
      return "tuffy";
    case Dialect::Lomrf:
      return "lomrf";
    case Dialect::Rockit:
      return "rockit";
  }
  return "alchemy";
}

std::optional<Dialect> dialect_from_name(std::string_view name) {
  for (Dialect d :
       {Dialect::Alchemy, Dialect::Pracmln, Dialect::Tuffy, Dialect::Lomrf, Dialect::Rockit}) {
    if (dialect_name(d) == name) return d;
  }
  return std::nullopt;
}

std::optional<DialectEvidence> detect_dialect(std::string_view text) {
  std::vector<detail::ScanError> ignored;
  const std::string blanked = detail::blank_comments(text, ignored);
  Found f;
  std::size_t begin = 0;
  while (begin <= blanked.size()) {
    std::size_t end = blanked.find('\n', begin);
    if (end == std::string::npos) end = blanked.size();
    scan_line(std::string_view(blanked).substr(begin, end - begin), begin, f);
    begin = end + 1;
  }
  for (auto* slot : {&f.rockit, &f.tuffy, &f.rockit_weak, &f.lomrf, &f.pracmln}) {
    if (*slot) return *slot;
  }
  return std::nullopt;
}

}  // namespace ksmc::grammar
