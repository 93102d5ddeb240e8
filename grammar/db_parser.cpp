// `.db` evidence files and query lists/files.
//
// A `.db` line is one of
//   p(A, B)   !p(A, B)   ?p(A, B)   0.7 p(A)      evidence (true, false, unknown, soft), an
//                                                 optional trailing '.' is accepted;
//   type = {A, B}                                 a domain declaration (ProbCog);
//   C = f(A)                                      a function mapping (LoMRF/Alchemy);
//   ---                                           separates databases (three or more dashes).
// Every argument in a .db line is a constant, whatever its case (`shape(c, round)` in pracmln
// databases names the constants c and round).

#include <algorithm>
#include <limits>
#include <set>

#include "grammar/db_simple_line.hpp"
#include "grammar/parse.hpp"
#include "grammar/scan.hpp"
#include "grammar/x3/grammar.hpp"

namespace ksmc::grammar {

namespace {

using detail::ParseContext;
using detail::StatementRange;
using detail::SyntaxError;

bool is_separator(const std::string& text, StatementRange r) {
  if (r.end - r.begin < 3) return false;
  for (std::size_t i = r.begin; i < r.end; ++i) {
    if (text[i] != '-') return false;
  }
  return true;
}

/// Comment blanking with its errors reported; returns the blanked text: `storage`, or the
/// file's own text when it has nothing to blank (a .db of 7 MB is not copied; issue 18).
const std::string& blank(SourceManager& sources, Diagnostics& diags, std::uint32_t file,
                         std::string& storage) {
  const std::string& text = sources.text(file);
  if (!detail::has_comment_or_bom(text)) return text;
  std::vector<detail::ScanError> errors;
  storage = detail::blank_comments(text, errors);
  for (const auto& e : errors) diags.error(sources.locate(file, e.offset), e.message);
  return storage;
}

}  // namespace

namespace {

/// Takes a piece: (database, first, last, expected atoms); may move the database out.
using PieceTaker = std::function<void(ast::Database&, bool, bool, std::size_t)>;

/// The statements of a registered .db file, handed to `take` in pieces of at most
/// `piece_atoms` atoms (and at the end of each database).
void parse_db_pieces(std::uint32_t file, SourceManager& sources, Diagnostics& diags,
                     std::size_t piece_atoms, const PieceTaker& take) {
  std::string storage;
  const std::string& blanked = blank(sources, diags, file, storage);
  // Blanking keeps every byte offset and newline: the file's own line starts serve.
  ParseContext pc{blanked.data(),   file,    &sources,
                  Dialect::Alchemy, nullptr, sources.line_starts(file)};
  const std::vector<StatementRange> ranges = detail::split_db_statements(blanked);
  ast::Database piece;
  piece.loc = sources.locate(file, 0);
  bool first = true;
  // One atom a statement, nearly always: reserving once saves moving every atom parsed so far
  // on each growth (an atom is about 200 bytes; 40 % of reading a large .db went there).
  piece.atoms.reserve(std::min(piece_atoms, ranges.size()));
  // `unread`: the statements not read yet, the current one included; on a database's first
  // piece, its atoms and those are the most atoms the database can have.
  auto hand_over = [&](bool last, std::size_t unread) {
    take(piece, first, last, first ? piece.atoms.size() + (last ? 0 : unread) : 0);
    first = last;
    piece.atoms.clear();
    piece.domains.clear();
  };
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const StatementRange r = ranges[k];
    if (is_separator(blanked, r)) {
      hand_over(true, 0);
      piece.loc = sources.locate(file, r.begin);
      continue;
    }
    if (piece.atoms.size() >= piece_atoms) hand_over(false, ranges.size() - k);
    if (auto e = detail::check_db_statement(blanked, r)) {
      diags.error(sources.locate(file, e->offset), e->message);
      continue;
    }
    const char* first_char = blanked.data() + r.begin;
    const char* last_char = blanked.data() + r.end;
    if (detail::parse_simple_evidence(pc, first_char, last_char, piece.atoms.emplace_back())) {
      continue;
    }
    piece.atoms.pop_back();
    try {
      detail::DbLine line;
      if (!detail::parse_db_line(pc, first_char, last_char, line)) {
        const std::string range = detail::number_out_of_range(blanked, r.begin, r.end);
        if (!range.empty()) throw SyntaxError(first_char, "soft evidence probability: " + range);
        throw SyntaxError(first_char,
                          "expected an evidence atom ('p(A, B)', '!p(A)', '?p(A)', "
                          "'0.7 p(A)'), a domain 'type = {A, B}', a function mapping "
                          "'C = f(A)' or '---', found '" +
                              detail::token_at(blanked, r.begin, r.end) + "'");
      }
      if (line.kind == detail::DbLine::Kind::Domain) {
        piece.domains.push_back(std::move(line.domain));
        continue;
      }
      if (line.atom.soft && !(line.atom.probability >= 0.0 && line.atom.probability <= 1.0)) {
        throw SyntaxError(first_char, "soft evidence probability must be between 0 and 1");
      }
      piece.atoms.push_back(std::move(line.atom));
    } catch (const SyntaxError& e) {
      diags.error(pc.loc(e.where), e.what());
    }
  }
  hand_over(true, 0);
}

}  // namespace

std::optional<ast::DbFile> parse_db_text(const std::string& name, std::string text,
                                         SourceManager& sources, Diagnostics& diags) {
  std::uint32_t file = sources.add(name, std::move(text));
  ast::DbFile out;
  // Each database in one piece, moved out whole.
  parse_db_pieces(
      file, sources, diags, std::numeric_limits<std::size_t>::max(),
      [&](ast::Database& db, bool, bool, std::size_t) { out.databases.push_back(std::move(db)); });
  return out;
}

std::optional<ast::DbFile> parse_db_file(const std::string& path, SourceManager& sources,
                                         Diagnostics& diags) {
  auto content = detail::read_whole_file(path);
  if (!content) return std::nullopt;
  return parse_db_text(path, std::move(*content), sources, diags);
}

bool parse_db_file_pieces(const std::string& path, SourceManager& sources, Diagnostics& diags,
                          std::size_t piece_atoms, const DbPieceSink& sink) {
  auto content = detail::read_whole_file(path);
  if (!content) return false;
  std::uint32_t file = sources.add(path, std::move(*content));
  parse_db_pieces(file, sources, diags, std::max<std::size_t>(piece_atoms, 1),
                  [&](ast::Database& db, bool first, bool last, std::size_t expected) {
                    sink(DbPiece{db, first, last, expected});
                  });
  return true;
}

std::optional<std::vector<ast::QueryItem>> parse_query_text(const std::string& name,
                                                            std::string text,
                                                            SourceManager& sources,
                                                            Diagnostics& diags) {
  std::uint32_t file = sources.add(name, std::move(text));
  std::string storage;
  const std::string& blanked = blank(sources, diags, file, storage);
  // Blanking keeps every byte offset and newline: the file's own line starts serve.
  ParseContext pc{blanked.data(),   file,    &sources,
                  Dialect::Alchemy, nullptr, sources.line_starts(file)};
  std::vector<ast::QueryItem> out;
  for (StatementRange r : detail::split_db_statements(blanked)) {
    if (auto e = detail::check_db_statement(blanked, r)) {
      diags.error(sources.locate(file, e->offset), e->message);
      continue;
    }
    const char* first = blanked.data() + r.begin;
    const char* last = blanked.data() + r.end;
    try {
      std::vector<ast::QueryItem> items;
      if (!detail::parse_query_items(pc, first, last, items)) {
        throw SyntaxError(first,
                          "expected a predicate name or an atom like 'friends(Anna, x)', "
                          "separated by ','");
      }
      for (auto& q : items) out.push_back(std::move(q));
    } catch (const SyntaxError& e) {
      diags.error(pc.loc(e.where), e.what());
    }
  }
  return out;
}

}  // namespace ksmc::grammar
