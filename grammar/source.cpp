#include "grammar/source.hpp"

#include <algorithm>
#include <limits>

namespace ksmc::grammar {

namespace {

template <class Offset>
void index_lines(const std::string& text, std::vector<Offset>& starts) {
  starts.push_back(0);
  for (std::size_t i = text.find('\n'); i != std::string::npos; i = text.find('\n', i + 1)) {
    starts.push_back(static_cast<Offset>(i + 1));
  }
}

/// Calls f with the file's line starts, whichever width they are stored in.
template <class F>
decltype(auto) with_starts(const std::vector<std::uint32_t>& narrow,
                           const std::vector<std::size_t>& wide, F&& f) {
  if (!wide.empty()) return f(wide);
  return f(narrow);
}

}  // namespace

std::uint32_t SourceManager::add(std::string name, std::string text) {
  File f{std::move(name), std::move(text), {}, {}};
  if (f.text.size() < std::numeric_limits<std::uint32_t>::max()) {
    index_lines(f.text, f.line_starts);
  } else {
    index_lines(f.text, f.wide_line_starts);
  }
  files_.push_back(std::move(f));
  return static_cast<std::uint32_t>(files_.size() - 1);
}

std::string_view SourceManager::line(std::uint32_t file, std::uint32_t line) const {
  if (file >= files_.size() || line == 0) return {};
  const File& f = files_[file];
  std::size_t begin = 0, end = 0;
  const bool found = with_starts(f.line_starts, f.wide_line_starts, [&](const auto& starts) {
    if (line > starts.size()) return false;
    begin = starts[line - 1];
    end = line < starts.size() ? starts[line] : f.text.size();
    return true;
  });
  if (!found) return {};
  std::string_view s(f.text);
  s = s.substr(begin, end - begin);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void SourceManager::release_text(std::uint32_t file) {
  File& f = files_.at(file);
  std::string().swap(f.text);
  std::vector<std::uint32_t>().swap(f.line_starts);
  std::vector<std::size_t>().swap(f.wide_line_starts);
}

SourceLoc SourceManager::locate(std::uint32_t file, std::size_t offset) const {
  const File& f = files_.at(file);
  if (f.line_starts.empty() && f.wide_line_starts.empty()) return SourceLoc{file, 0, 0};
  return with_starts(f.line_starts, f.wide_line_starts, [&](const auto& starts) {
    auto it = std::upper_bound(starts.begin(), starts.end(), offset);
    auto line = static_cast<std::uint32_t>(it - starts.begin());
    auto col = static_cast<std::uint32_t>(offset - starts[line - 1] + 1);
    return SourceLoc{file, line, col};
  });
}

}  // namespace ksmc::grammar
