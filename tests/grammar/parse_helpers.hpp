#pragma once
// Small helpers shared by the grammar tests: parse a text and keep the rendered diagnostics.

#include <string>

#include "grammar/parse.hpp"

namespace ksmc::grammar::testing {

struct MlnResult {
  SourceManager sources;
  Diagnostics diags{WarningOptions{}, 1000};
  ast::MlnFile file;
  std::string rendered;  ///< diags.render(sources)
};

inline MlnResult parse_mln(const std::string& text, Dialect dialect = Dialect::Alchemy,
                           const std::string& name = "test.mln") {
  MlnResult r;
  ParseOptions options;
  options.dialect = dialect;
  auto f = parse_mln_text(name, text, r.sources, r.diags, options);
  if (f) r.file = std::move(*f);
  r.rendered = r.diags.render(r.sources);
  return r;
}

/// Only the `file:line:col: severity: message` lines of a rendering (no snippets).
inline std::string message_lines(const std::string& rendered) {
  std::string out, line;
  for (char c : rendered) {
    if (c != '\n') {
      line += c;
      continue;
    }
    if (line.rfind("  ", 0) != 0) out += line + "\n";
    line.clear();
  }
  return out;
}

/// The formula of the only (or the index-th) formula statement.
inline const ast::Formula& formula_at(const MlnResult& r, std::size_t index = 0) {
  std::size_t seen = 0;
  for (const auto& s : r.file.statements) {
    if (s.kind == ast::Statement::Kind::Formula && seen++ == index) return s.formula.formula;
  }
  static const ast::Formula none;
  return none;
}

inline const ast::FormulaDecl& decl_at(const MlnResult& r, std::size_t index = 0) {
  std::size_t seen = 0;
  for (const auto& s : r.file.statements) {
    if (s.kind == ast::Statement::Kind::Formula && seen++ == index) return s.formula;
  }
  static const ast::FormulaDecl none;
  return none;
}

}  // namespace ksmc::grammar::testing
