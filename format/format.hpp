#pragma once
/// `ksmc fmt`: one canonical layout of `.mln` and `.db` files (docs/editing.md).
///
/// The formatter never adds, drops or reorders a token: it only rewrites the white space
/// between tokens, so every comment and every parenthesis the user wrote stays. What it changes:
///  - one space around `^`, `v`, `=>`, `<=>`, `=`, `!=`, after `,`; none inside `( )` and `{ }`,
///    before `,` and before a final `.`; none after a prefix `!`;
///  - statements start in column 0, continuation lines of a statement are indented by 4;
///  - runs of blank lines become one blank line; no blank lines at the start or end; one final
///    newline; no trailing white space (block comments are kept byte for byte);
///  - in a group of lines without a blank line, the formulas after weights (and the atoms
///    after soft-evidence probabilities) start in one column;
///  - line ends stay as they were (LF or CRLF, by the first line end of the file).
/// Before it returns, the result is parsed again and must give the same syntax tree and the
/// same messages as the input; otherwise formatting fails with an error (no output).

#include <optional>
#include <string>

#include "grammar/diagnostics.hpp"
#include "grammar/parse.hpp"
#include "grammar/source.hpp"

namespace ksmc::format {

enum class FileKind { Mln, Db };

/// `.db` (any case) is evidence; everything else is a model.
FileKind kind_of_path(const std::string& path);

struct FormatOptions {
  /// Precedence of ^ and v, used when checking that the result means the same.
  grammar::Dialect dialect = grammar::Dialect::Alchemy;
};

/// Formats `text`, the content of the file shown as `name` (#include is resolved relative to
/// it). Returns nullopt when the file has errors (they are in `diags`, located in `sources`):
/// a file with syntax errors is not formatted.
std::optional<std::string> format_source(const std::string& name, const std::string& text,
                                         FileKind kind, const FormatOptions& options,
                                         grammar::SourceManager& sources,
                                         grammar::Diagnostics& diags);

}  // namespace ksmc::format
