#pragma once
/// A unified diff of two texts by lines, as `ksmc fmt --check` prints it.

#include <string>

namespace ksmc::format {

/// `--- a_name` / `+++ b_name` and hunks with 3 lines of context; empty when a == b. Lines are
/// matched exactly (a longest common subsequence between the common prefix and suffix; past
/// 3,000 lines in between, the middle is shown as one replaced block).
std::string unified_diff(const std::string& a, const std::string& b, const std::string& a_name,
                         const std::string& b_name);

}  // namespace ksmc::format
