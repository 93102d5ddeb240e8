#pragma once
/// Lexical pre-pass shared by the `.mln`, `.db` and query parsers (no Spirit here):
///  - comments are blanked to spaces (newlines kept) so byte offsets stay those of the source;
///  - the text is split into statements (a line plus its continuation lines);
///  - constructs of other MLN systems that ksmc does not support, and characters that belong to
///    no construct, are found before the grammar runs so that they get a clear, located message
///    instead of a confusing parse error.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/parse.hpp"

namespace ksmc::grammar::detail {

/// A problem found by the scanner: byte offset into the text and a message.
struct ScanError {
  std::size_t offset = 0;
  std::string message;
};

/// Replaces `// ...` and `/* ... */` by spaces (newlines inside block comments are kept).
/// Quoted strings are respected ("a//b" is not a comment). An unterminated `/*` is reported at
/// the `/*` and blanks the rest of the text.
std::string blank_comments(std::string_view text, std::vector<ScanError>& errors);
/// False when blank_comments would return the text unchanged and without errors: no `//`, no
/// `/*` and no UTF-8 byte order mark anywhere (also inside quotes: then it may say true).
bool has_comment_or_bom(std::string_view text);

/// A statement: the byte range [begin, end) of the blanked text (may span several lines).
struct StatementRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// Splits blanked `.mln` text into statements. A statement is one line, continued on the next
/// non-blank line when
///  - it ends with a binary connective (`^`, `v`, `=>`, `<=>`), or the next line starts with
///    `^`, `=>` or `<=>`; blank lines in between are skipped;
///  - or a parenthesis/brace is still open (continuation inside parentheses stops at a blank
///    line, so that an unclosed '(' does not swallow the rest of the file).
/// Leading/trailing white space is trimmed; blank statements are dropped.
std::vector<StatementRange> split_mln_statements(std::string_view blanked);

/// Splits blanked `.db` text: one statement per line, continued while a brace is open (a
/// domain declaration over several lines; again stopping at a blank line).
std::vector<StatementRange> split_db_statements(std::string_view blanked);

/// Looks at one `.mln` statement for constructs of other systems that are recognised but not
/// supported (RockIt `conf:` weights and cardinality, LoMRF `t++` and `:-`, pracmln `P(F)=p`
/// and `#unique`, Alchemy internal predicates, ...) and for characters that belong to no
/// construct. Returns the first problem, located at the offending token. Directives (`#...`)
/// are handled by the caller and not checked here.
/// `dialect` allows what that dialect reads (LoMRF: `t++`, `t--`).
std::optional<ScanError> check_mln_statement(std::string_view blanked, StatementRange range,
                                             Dialect dialect = Dialect::Alchemy);

/// The same for a `.db` or query statement (only unknown characters and unterminated strings).
std::optional<ScanError> check_db_statement(std::string_view blanked, StatementRange range);

/// For "expected ')'" messages: the offset of the innermost '(' that is still open at `pos`,
/// scanning from `begin`; nullopt when every '(' before pos is closed.
std::optional<std::size_t> find_open_paren(std::string_view text, std::size_t begin,
                                           std::size_t pos, char open = '(', char close = ')');

/// The token that ends just before `pos` (skipping white space), for "after 'X'" messages.
std::string previous_token(std::string_view text, std::size_t begin, std::size_t pos);

/// The token that starts at `pos` (after white space); empty at the end of the statement.
std::string token_at(std::string_view text, std::size_t pos, std::size_t end);

/// When the statement text at `pos` starts with a number out of the range of a double (`1e400`,
/// `-1e309`), the message saying so (for a weight or a probability), else empty.
std::string number_out_of_range(std::string_view text, std::size_t pos, std::size_t end);

/// The whole content of a file, or nullopt when it cannot be read.
std::optional<std::string> read_whole_file(const std::string& path);

/// Offset of the first non-space byte at or after pos (or end).
std::size_t skip_space(std::string_view text, std::size_t pos, std::size_t end);

}  // namespace ksmc::grammar::detail
