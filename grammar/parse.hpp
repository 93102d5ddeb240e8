#pragma once
/// Entry points of the `.mln`, `.db` and query grammars (Boost.Spirit X3 inside; no Spirit type
/// crosses this header). Every syntax error is added to `diags` with its location; parsing
/// recovers at the next line/statement where it can so that several errors are reported at once.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/source.hpp"

namespace ksmc::grammar {

/// The MLN system a file was written for (docs/dialects.md). Precedence of ^ and v differs:
/// Alchemy (and Tuffy, LoMRF, RockIt) bind ^ tighter than v; ProbCog and pracmln bind v tighter
/// than ^. All: ! > {^,v} > => > <=>. The dialect also decides what some constructs mean
/// (Tuffy's world assumption, LoMRF's definite clauses, RockIt's `conf:` weights, ...).
enum class Dialect { Alchemy, Pracmln, Tuffy, Lomrf, Rockit };

struct ParseOptions {
  Dialect dialect = Dialect::Alchemy;  ///< see Dialect
  int max_include_depth = 32;          ///< nesting bound for #include (cycles are errors)
};

/// Reads `path` (and, recursively, its `#include "file"` relative to the including file).
/// Returns nullopt when the file cannot be read; otherwise the statements that parsed (check
/// diags.has_errors()).
std::optional<ast::MlnFile> parse_mln_file(const std::string& path, SourceManager& sources,
                                           Diagnostics& diags, const ParseOptions& options = {});
/// Parses text given under a display name; includes are resolved relative to `name`'s folder.
std::optional<ast::MlnFile> parse_mln_text(const std::string& name, std::string text,
                                           SourceManager& sources, Diagnostics& diags,
                                           const ParseOptions& options = {});

/// `.db` evidence: atoms, `!`/`?` atoms, soft evidence, domain declarations, `---` separators,
/// function mappings `C = f(A)`.
std::optional<ast::DbFile> parse_db_file(const std::string& path, SourceManager& sources,
                                         Diagnostics& diags);
std::optional<ast::DbFile> parse_db_text(const std::string& name, std::string text,
                                         SourceManager& sources, Diagnostics& diags);

/// A piece of a database, as parse_db_file_pieces hands it over: `db` holds the domain
/// declarations and atoms read since the previous piece (its loc is the database's); `first`
/// and `last` mark a database's first and final piece; `expected_atoms` is, on a first piece,
/// the number of statements left in the file (a hint for reserving).
struct DbPiece {
  const ast::Database& db;
  bool first = true;
  bool last = true;
  std::size_t expected_atoms = 0;
};
using DbPieceSink = std::function<void(const DbPiece&)>;
/// parse_db_file without holding the whole file's atoms at once: every `piece_atoms` atoms (and
/// at the end of each database) the piece read so far goes to `sink` and is cleared. The same
/// statements, diagnostics and order as parse_db_file. False when the file cannot be read.
bool parse_db_file_pieces(const std::string& path, SourceManager& sources, Diagnostics& diags,
                          std::size_t piece_atoms, const DbPieceSink& sink);

/// A query list as given to `-q` ("smokes,friends(Anna,x)"), or a query file (one or more items
/// a line, comma-separated, `//` comments). Locations point into the registered text.
std::optional<std::vector<ast::QueryItem>> parse_query_text(const std::string& name,
                                                            std::string text,
                                                            SourceManager& sources,
                                                            Diagnostics& diags);

/// Fully parenthesized printing: every binary/n-ary connective and quantifier in parentheses,
/// so the output means the same in both dialects and re-parses to an equal AST.
std::string print_formula(const ast::Formula& f);
std::string print_term(const ast::Term& t);
std::string print_expr(const ast::Expr& e);
/// A whole file as re-parsable `.mln` text (declarations, then formulas, one per line).
std::string print_mln(const ast::MlnFile& file);
std::string print_db(const ast::DbFile& file);

}  // namespace ksmc::grammar
