#pragma once
/// Positions as LSP counts them (0-based line, UTF-16 code units in the line) against byte
/// offsets into UTF-8 text, and incremental edits of a document.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ksmc::lsp {

struct Position {
  std::size_t line = 0;
  std::size_t character = 0;  ///< UTF-16 code units from the line start
  friend bool operator==(const Position&, const Position&) = default;
};

/// Line starts of one text, for converting in both directions. A line ends at '\n'; a '\r'
/// before it belongs to the line (counted like any character, as LSP clients do for CRLF text
/// only up to the '\r').
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  /// The position of a byte offset (clamped to the text; inside a UTF-8 sequence, its start).
  [[nodiscard]] Position position(std::size_t offset) const;
  /// The byte offset of a position: past the line's end it is the line's end (before "\r\n"),
  /// past the last line the text's end.
  [[nodiscard]] std::size_t offset(Position p) const;
  [[nodiscard]] std::size_t line_count() const { return starts_.size(); }
  /// Byte offset of the start of a 0-based line (the text's end past the last line).
  [[nodiscard]] std::size_t line_start(std::size_t line) const;

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
};

/// A character of an MLN name: an ASCII letter or digit, '_', or a byte of a UTF-8 sequence.
[[nodiscard]] inline bool is_ident_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') || c == '_' ||
         u >= 0x80;
}

/// Replaces the text between two positions (an LSP TextDocumentContentChangeEvent with range).
void apply_edit(std::string& text, Position from, Position to, std::string_view replacement);

}  // namespace ksmc::lsp
