#include "lsp/text.hpp"

#include <algorithm>

namespace ksmc::lsp {

namespace {

/// Length in bytes of the UTF-8 sequence starting with byte c (1 for invalid bytes, so that
/// garbage still advances).
std::size_t sequence_length(unsigned char c) {
  if (c < 0xC0) return 1;
  if (c < 0xE0) return 2;
  if (c < 0xF0) return 3;
  if (c < 0xF8) return 4;
  return 1;
}

}  // namespace

LineIndex::LineIndex(std::string_view text) : text_(text) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts_.push_back(i + 1);
  }
}

std::size_t LineIndex::line_start(std::size_t line) const {
  return line < starts_.size() ? starts_[line] : text_.size();
}

Position LineIndex::position(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  const std::size_t line = static_cast<std::size_t>(it - starts_.begin()) - 1;
  std::size_t units = 0;
  std::size_t i = starts_[line];
  while (i < offset) {
    const std::size_t len = sequence_length(static_cast<unsigned char>(text_[i]));
    if (i + len > offset) break;  // offset inside a sequence: its start
    units += len == 4 ? 2 : 1;    // 4-byte sequences are surrogate pairs in UTF-16
    i += len;
  }
  return Position{line, units};
}

std::size_t LineIndex::offset(Position p) const {
  if (p.line >= starts_.size()) return text_.size();
  std::size_t end = p.line + 1 < starts_.size() ? starts_[p.line + 1] - 1 : text_.size();
  const bool has_newline = p.line + 1 < starts_.size();
  if (has_newline && end > starts_[p.line] && text_[end - 1] == '\r') --end;
  std::size_t i = starts_[p.line];
  std::size_t units = 0;
  while (i < end && units < p.character) {
    const std::size_t len = sequence_length(static_cast<unsigned char>(text_[i]));
    units += len == 4 ? 2 : 1;
    i = std::min(i + len, end);
  }
  return i;
}

void apply_edit(std::string& text, Position from, Position to, std::string_view replacement) {
  const LineIndex index(text);
  std::size_t a = index.offset(from);
  std::size_t b = index.offset(to);
  if (b < a) std::swap(a, b);
  text.replace(a, b - a, replacement);
}

}  // namespace ksmc::lsp
