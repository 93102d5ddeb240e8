#pragma once
/// The white-space rewriting behind format_source (format/format.hpp), on a token list.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "format/tokens.hpp"

namespace ksmc::format::detail {

/// A statement of the file: the byte range [begin, end) of its tokens, and where its weight (or
/// soft-evidence probability) ends, 0 when it has none to align.
struct StatementSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t weight_end = 0;
};

/// Lays out `text` (tokens from tokenize(text); statements sorted, not overlapping).
std::string layout(std::string_view text, const std::vector<Token>& tokens,
                   const std::vector<StatementSpan>& statements);

}  // namespace ksmc::format::detail
