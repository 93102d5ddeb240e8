#include "format/format.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <utility>

#include "format/layout.hpp"
#include "format/tokens.hpp"
#include "grammar/scan.hpp"

namespace ksmc::format {

namespace {

using detail::StatementSpan;

/// What a parse left behind, for comparing the input with the output.
struct Parsed {
  std::optional<grammar::ast::MlnFile> mln;
  std::optional<grammar::ast::DbFile> db;
  std::vector<std::pair<grammar::Severity, std::string>> messages;
  friend bool operator==(const Parsed&, const Parsed&) = default;
};

Parsed parse(const std::string& name, const std::string& text, FileKind kind,
             const FormatOptions& options, grammar::SourceManager& sources,
             grammar::Diagnostics& diags) {
  Parsed p;
  if (kind == FileKind::Mln) {
    grammar::ParseOptions po;
    po.dialect = options.dialect;
    p.mln = grammar::parse_mln_text(name, text, sources, diags, po);
  } else {
    p.db = grammar::parse_db_text(name, text, sources, diags);
  }
  for (const grammar::Diagnostic& d : diags.sorted())
    p.messages.emplace_back(d.severity, d.message);
  return p;
}

/// Statement ranges of the file, with the end of each weight that lines up with its neighbours.
std::vector<StatementSpan> statements(const std::string& text, FileKind kind,
                                      const grammar::SourceManager& sources, std::uint32_t file,
                                      const Parsed& parsed, const std::vector<Token>& toks) {
  std::vector<grammar::detail::ScanError> ignored;
  const std::string blanked = grammar::detail::blank_comments(text, ignored);
  const auto ranges = kind == FileKind::Mln ? grammar::detail::split_mln_statements(blanked)
                                            : grammar::detail::split_db_statements(blanked);
  // Weighted formulas of this file by their first line and column.
  std::map<std::pair<std::uint32_t, std::uint32_t>, const grammar::ast::FormulaDecl*> weighted;
  if (parsed.mln) {
    for (const auto& s : parsed.mln->statements) {
      if (s.kind != grammar::ast::Statement::Kind::Formula || !s.formula.has_weight) continue;
      if (s.formula.loc.file != file) continue;
      weighted[{s.formula.loc.line, s.formula.loc.col}] = &s.formula;
    }
  }
  std::vector<StatementSpan> out;
  std::size_t ti = 0;
  for (const auto& r : ranges) {
    StatementSpan span{r.begin, r.end, 0};
    while (ti < toks.size() && toks[ti].begin < r.begin) ++ti;
    if (kind == FileKind::Mln) {
      const grammar::SourceLoc loc = sources.locate(file, r.begin);
      if (auto it = weighted.find({loc.line, loc.col}); it != weighted.end()) {
        std::size_t w = r.begin;
        if (text[w] == '@') w = grammar::detail::skip_space(text, w + 1, r.end);
        span.weight_end = w + it->second->weight_text.size();
      }
    } else if (ti + 1 < toks.size() && toks[ti].kind == Token::Kind::Word &&
               toks[ti + 1].kind == Token::Kind::Word && toks[ti + 1].begin < r.end &&
               std::isdigit(static_cast<unsigned char>(text[toks[ti].begin])) != 0) {
      span.weight_end = toks[ti].end;  // soft evidence `0.7 p(A)`
    }
    out.push_back(span);
  }
  return out;
}

}  // namespace

FileKind kind_of_path(const std::string& path) {
  if (path.size() < 3) return FileKind::Mln;
  std::string ext = path.substr(path.size() - 3);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".db" ? FileKind::Db : FileKind::Mln;
}

std::optional<std::string> format_source(const std::string& name, const std::string& text,
                                         FileKind kind, const FormatOptions& options,
                                         grammar::SourceManager& sources,
                                         grammar::Diagnostics& diags) {
  // Compared with default warning switches, so that -Wno flags cannot hide a difference.
  grammar::SourceManager before_sources;
  grammar::Diagnostics before_diags;
  const Parsed before = parse(name, text, kind, options, before_sources, before_diags);
  if (before_diags.has_errors()) {
    parse(name, text, kind, options, sources, diags);  // the errors, for the caller to show
    return std::nullopt;
  }
  const std::vector<Token> toks = tokenize(text);
  std::string result =
      detail::layout(text, toks, statements(text, kind, before_sources, 0, before, toks));

  // The result must read exactly as the input did (same tree, same messages).
  grammar::SourceManager after_sources;
  grammar::Diagnostics after_diags;
  const Parsed after = parse(name, result, kind, options, after_sources, after_diags);
  if (!(after == before)) {
    const std::uint32_t file = sources.add(name, text);
    diags.error(sources.locate(file, 0),
                "formatting would change what this file means (a bug in ksmc fmt; please report "
                "it); the file is left as it is");
    return std::nullopt;
  }
  return result;
}

}  // namespace ksmc::format
