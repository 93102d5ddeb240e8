#include "format/diff.hpp"

#include <algorithm>
#include <cstdint>
#include <string_view>
#include <vector>

namespace ksmc::format {

namespace {

constexpr std::size_t kContext = 3;
constexpr std::size_t kMaxLcs = 3000;

std::vector<std::string_view> split_lines(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (pos < s.size()) {
    std::size_t nl = s.find('\n', pos);
    if (nl == std::string_view::npos) nl = s.size() - 1;
    out.push_back(s.substr(pos, nl + 1 - pos));
    pos = nl + 1;
  }
  return out;
}

/// One line of the edit script: ' ' kept, '-' removed, '+' added.
struct Edit {
  char op;
  std::string_view line;
};

std::vector<Edit> edit_script(const std::vector<std::string_view>& a,
                              const std::vector<std::string_view>& b) {
  std::size_t pre = 0;
  while (pre < a.size() && pre < b.size() && a[pre] == b[pre]) ++pre;
  std::size_t suf = 0;
  while (suf < a.size() - pre && suf < b.size() - pre &&
         a[a.size() - 1 - suf] == b[b.size() - 1 - suf]) {
    ++suf;
  }
  std::vector<Edit> out;
  for (std::size_t i = 0; i < pre; ++i) out.push_back({' ', a[i]});
  const std::size_t n = a.size() - pre - suf, m = b.size() - pre - suf;
  if (n <= kMaxLcs && m <= kMaxLcs) {
    // lcs[i][j]: length of the LCS of a[pre+i..] and b[pre+j..].
    std::vector<std::vector<std::uint16_t>> lcs(n + 1, std::vector<std::uint16_t>(m + 1, 0));
    for (std::size_t i = n; i-- > 0;) {
      for (std::size_t j = m; j-- > 0;) {
        lcs[i][j] = a[pre + i] == b[pre + j] ? static_cast<std::uint16_t>(lcs[i + 1][j + 1] + 1)
                                             : std::max(lcs[i + 1][j], lcs[i][j + 1]);
      }
    }
    std::size_t i = 0, j = 0;
    while (i < n || j < m) {
      if (i < n && j < m && a[pre + i] == b[pre + j]) {
        out.push_back({' ', a[pre + i]});
        ++i;
        ++j;
      } else if (j < m && (i == n || lcs[i][j + 1] > lcs[i + 1][j])) {
        out.push_back({'+', b[pre + j++]});
      } else {
        out.push_back({'-', a[pre + i++]});
      }
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) out.push_back({'-', a[pre + i]});
    for (std::size_t j = 0; j < m; ++j) out.push_back({'+', b[pre + j]});
  }
  for (std::size_t i = a.size() - suf; i < a.size(); ++i) out.push_back({' ', a[i]});
  return out;
}

std::string range(std::size_t start, std::size_t count) {
  // Unified diff: a hunk of 0 lines names the line before it.
  return std::to_string(count == 0 ? start : start + 1) + "," + std::to_string(count);
}

}  // namespace

std::string unified_diff(const std::string& a_text, const std::string& b_text,
                         const std::string& a_name, const std::string& b_name) {
  if (a_text == b_text) return {};
  const std::vector<Edit> edits = edit_script(split_lines(a_text), split_lines(b_text));
  std::string out = "--- " + a_name + "\n+++ " + b_name + "\n";
  std::size_t k = 0;
  // Line numbers (0-based) in a and b at edit k.
  std::vector<std::size_t> at_a(edits.size() + 1, 0), at_b(edits.size() + 1, 0);
  for (std::size_t e = 0; e < edits.size(); ++e) {
    at_a[e + 1] = at_a[e] + (edits[e].op != '+' ? 1 : 0);
    at_b[e + 1] = at_b[e] + (edits[e].op != '-' ? 1 : 0);
  }
  while (k < edits.size()) {
    if (edits[k].op == ' ') {
      ++k;
      continue;
    }
    // A hunk: from kContext lines before this change to kContext lines after the last change
    // that is within 2 * kContext of the previous one.
    const std::size_t start = k >= kContext ? k - kContext : 0;
    std::size_t end = k;
    std::size_t last_change = k;
    while (end < edits.size()) {
      if (edits[end].op != ' ') last_change = end;
      if (end - last_change > 2 * kContext) break;
      ++end;
    }
    end = std::min(edits.size(), last_change + 1 + kContext);
    out += "@@ -" + range(at_a[start], at_a[end] - at_a[start]) + " +" +
           range(at_b[start], at_b[end] - at_b[start]) + " @@\n";
    for (std::size_t e = start; e < end; ++e) {
      out += edits[e].op;
      out += edits[e].line;
      if (edits[e].line.empty() || edits[e].line.back() != '\n')
        out += "\n\\ No newline at end of file\n";
    }
    k = end;
  }
  return out;
}

}  // namespace ksmc::format
