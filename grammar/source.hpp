#pragma once
/// Source files held in memory for diagnostics: names, texts, and line lookup.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ksmc::grammar {

/// A position in a source file. Lines and columns are 1-based; line 0 means "no location".
/// `file` indexes SourceManager. Columns count bytes.
struct SourceLoc {
  std::uint32_t file = 0;
  std::uint32_t line = 0;
  std::uint32_t col = 0;

  [[nodiscard]] bool valid() const { return line != 0; }
  friend bool operator==(const SourceLoc&, const SourceLoc&) = default;
  friend auto operator<=>(const SourceLoc&, const SourceLoc&) = default;
};

/// Owns the text of every file read in one run (models, includes, evidence, query files) so that
/// diagnostics can show the source line. File ids are stable for the manager's lifetime.
class SourceManager {
 public:
  /// Adds a file's text under a display name (the path as the user wrote it); returns its id.
  std::uint32_t add(std::string name, std::string text);
  [[nodiscard]] const std::string& name(std::uint32_t file) const { return files_.at(file).name; }
  [[nodiscard]] const std::string& text(std::uint32_t file) const { return files_.at(file).text; }
  /// The text of a 1-based line without its newline; empty when out of range.
  [[nodiscard]] std::string_view line(std::uint32_t file, std::uint32_t line) const;
  /// Byte offsets of the file's line starts (the first is 0); empty for a file of 4 GiB or more.
  [[nodiscard]] std::span<const std::uint32_t> line_starts(std::uint32_t file) const {
    return files_.at(file).line_starts;
  }
  /// Converts a byte offset into the file to a location.
  [[nodiscard]] SourceLoc locate(std::uint32_t file, std::size_t offset) const;
  [[nodiscard]] std::size_t size() const { return files_.size(); }
  /// Frees a file's text and line index; its name stays. Its lines are empty from then on and
  /// offsets into it locate nowhere (line 0): for files nothing will be located in any more.
  void release_text(std::uint32_t file);

 private:
  struct File {
    std::string name;
    std::string text;
    // Byte offset of each line start: 4 bytes a line (a .db of 330,000 lines kept 2.6 MB in
    // 8-byte offsets; issue 18), 8 in wide_line_starts for a file of 4 GiB or more.
    std::vector<std::uint32_t> line_starts;
    std::vector<std::size_t> wide_line_starts;
  };
  std::vector<File> files_;
};

}  // namespace ksmc::grammar
