#pragma once
// Shared checks of the libFuzzer targets: parsing never crashes, and whatever parses without
// error prints to text that parses back, without error, to an equal AST (in both dialects).

#include <cstdlib>
#include <string>

#include "grammar/parse.hpp"

namespace ksmc::fuzz {

/// A name in a folder that does not exist, so that `#include` never reads real files.
inline const char* const kFuzzName = "/nonexistent-ksmc-fuzz/input";

/// Aborts (a finding for libFuzzer) when `ok` is false.
inline void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace ksmc::fuzz
