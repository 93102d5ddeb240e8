#pragma once
/// Spirit-free interface to the X3 rules (defined in grammar_def.hpp, instantiated once in
/// grammar.cpp). Each function parses one statement [first, last) of the comment-blanked text
/// straight into grammar::ast values.
///
/// Contract of every parse_* function:
///  - returns true when the whole range matched, with `out` filled;
///  - returns false when the statement does not have this shape at all (nothing committed), so
///    the caller may try another statement kind;
///  - throws SyntaxError once the shape is certain and something is wrong, located at the
///    offending byte, with a message in words ("expected ')' to close '(' opened at 3:7").

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/parse.hpp"
#include "grammar/source.hpp"

namespace ksmc::grammar::detail {

/// A located syntax error (internal; converted to a Diagnostic by the caller).
struct SyntaxError : std::runtime_error {
  SyntaxError(const char* where_, std::string message)
      : std::runtime_error(message), where(where_) {}
  const char* where;
};

/// A warning noticed while parsing (emitted by the caller once the statement succeeded).
struct PendingWarning {
  std::string name;
  SourceLoc loc;
  std::string message;
};

/// What the semantic actions see: how to turn a pointer into a location, and the dialect.
struct ParseContext {
  const char* base = nullptr;  ///< start of the file's (blanked) text
  std::uint32_t file = 0;
  const SourceManager* sources = nullptr;
  Dialect dialect = Dialect::Alchemy;
  std::vector<PendingWarning>* warnings = nullptr;

  /// Byte offsets of the line starts of the text (from line_starts(), or the SourceManager's
  /// when the text has the file's lines); when empty, loc() asks the SourceManager. Not owned.
  std::span<const std::uint32_t> lines;
  mutable std::size_t hint = 0;  ///< index into lines of the last lookup (positions mostly grow)
  /// Current nesting of formulas/terms/weights (guards the recursive descent's stack).
  mutable int depth = 0;
  /// Deepest nesting accepted; deeper input gets an error instead of a stack overflow.
  static constexpr int kMaxDepth = 200;

  [[nodiscard]] SourceLoc loc(const char* p) const {
    auto off = static_cast<std::size_t>(p - base);
    if (lines.empty()) return sources->locate(file, off);
    if (hint >= lines.size() || lines[hint] > off) hint = 0;
    while (hint + 1 < lines.size() && lines[hint + 1] <= off) ++hint;
    return SourceLoc{file, static_cast<std::uint32_t>(hint + 1),
                     static_cast<std::uint32_t>(off - lines[hint] + 1)};
  }
};

/// Byte offsets at which the lines of `text` start (for ParseContext::lines).
/// Empty for a text of 4 GiB or more (ParseContext::loc then asks the SourceManager).
std::vector<std::uint32_t> line_starts(std::string_view text);

/// `type = {A, B}` / `t = {1,...,20}`.
bool parse_domain(const ParseContext& ctx, const char* first, const char* last,
                  ast::DomainDecl& out);
/// Alchemy function declaration `person motherOf(person)`.
bool parse_function_decl(const ParseContext& ctx, const char* first, const char* last,
                         ast::FunctionDecl& out);
/// A declaration-shaped line: `[*]name(type[!|?], ...)` with identifier arguments only.
bool parse_predicate_decl(const ParseContext& ctx, const char* first, const char* last,
                          ast::PredicateDecl& out);
/// `[@][weight] formula [.]`.
bool parse_formula_decl(const ParseContext& ctx, const char* first, const char* last,
                        ast::FormulaDecl& out);

/// For error messages: parses a leading `[@]weight` and sets `end` just after it. Never throws.
bool parse_weight_prefix(const ParseContext& ctx, const char* first, const char* last,
                         const char*& end);

/// One `.db` line: evidence atom, function mapping or domain declaration.
struct DbLine {
  enum class Kind { Atom, Domain };
  Kind kind = Kind::Atom;
  ast::EvidenceAtom atom;
  ast::DomainDecl domain;
};
bool parse_db_line(const ParseContext& ctx, const char* first, const char* last, DbLine& out);

/// Query items `smokes, friends(Anna,x)` (comma and/or white-space separated).
bool parse_query_items(const ParseContext& ctx, const char* first, const char* last,
                       std::vector<ast::QueryItem>& out);

}  // namespace ksmc::grammar::detail
