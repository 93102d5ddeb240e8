// libFuzzer target for `ksmc fmt`: on any model that reads without errors, formatting succeeds
// (it never reports that it would change the meaning) and formatting again changes nothing.
#include <cstddef>
#include <cstdint>

#include "format/format.hpp"
#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ksmc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (auto kind : {format::FileKind::Mln, format::FileKind::Db}) {
    grammar::SourceManager sources;
    grammar::Diagnostics diags;
    auto once = format::format_source(fuzz::kFuzzName, text, kind, {}, sources, diags);
    if (!once) {
      for (const auto& d : diags.sorted()) {
        fuzz::check(d.message.find("formatting would change") == std::string::npos);
      }
      continue;
    }
    grammar::SourceManager s2;
    grammar::Diagnostics d2;
    auto twice = format::format_source(fuzz::kFuzzName, *once, kind, {}, s2, d2);
    fuzz::check(twice.has_value() && *twice == *once);
  }
  return 0;
}
