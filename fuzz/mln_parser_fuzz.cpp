// libFuzzer target for the .mln grammar (and the query grammar, on the same input).

#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ksmc::grammar;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (Dialect dialect : {Dialect::Alchemy, Dialect::Pracmln}) {
    SourceManager sources;
    Diagnostics diags;
    ParseOptions options;
    options.dialect = dialect;
    auto file = parse_mln_text(ksmc::fuzz::kFuzzName, text, sources, diags, options);
    ksmc::fuzz::check(file.has_value());
    (void)diags.render(sources);
    if (diags.has_errors()) continue;
    const std::string printed = print_mln(*file);
    for (Dialect again : {Dialect::Alchemy, Dialect::Pracmln}) {
      SourceManager s2;
      Diagnostics d2;
      ParseOptions o2;
      o2.dialect = again;
      auto reparsed = parse_mln_text(ksmc::fuzz::kFuzzName, printed, s2, d2, o2);
      ksmc::fuzz::check(reparsed.has_value());
      // The printed file reads back the same in its own dialect; in the other one too, unless it
      // uses a construct of its own dialect only (pracmln '?x', '#unique', ...), which is an error.
      if (again != dialect && d2.has_errors()) continue;
      ksmc::fuzz::check(!d2.has_errors() && d2.warning_count() == 0);
      ksmc::fuzz::check(*reparsed == *file);
    }
  }
  SourceManager sources;
  Diagnostics diags;
  (void)parse_query_text("-q", text, sources, diags);
  (void)diags.render(sources);
  return 0;
}
