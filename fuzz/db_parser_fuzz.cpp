// libFuzzer target for the .db grammar.

#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ksmc::grammar;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SourceManager sources;
  Diagnostics diags;
  auto file = parse_db_text(ksmc::fuzz::kFuzzName, text, sources, diags);
  ksmc::fuzz::check(file.has_value());
  (void)diags.render(sources);
  if (diags.has_errors()) return 0;
  const std::string printed = print_db(*file);
  SourceManager s2;
  Diagnostics d2;
  auto reparsed = parse_db_text(ksmc::fuzz::kFuzzName, printed, s2, d2);
  ksmc::fuzz::check(reparsed.has_value() && !d2.has_errors());
  ksmc::fuzz::check(*reparsed == *file);
  return 0;
}
