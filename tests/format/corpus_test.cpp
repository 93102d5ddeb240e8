// Every .mln and .db file in the repository (tests, examples, rules, fuzzer regressions) that
// reads without errors: `ksmc fmt` output is a fixed point, and the normalized model
// (engine::print_model) is the same before and after.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/model/builder.hpp"
#include "engine/model/model_text.hpp"
#include "format/format.hpp"

namespace ksmc::format {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<std::string> normalized_model(const std::string& name, const std::string& text) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_text(name, text, sources, diags);
  if (!mln || diags.has_errors()) return std::nullopt;
  auto built = engine::build_model(*mln, {}, diags);
  if (!built) return std::nullopt;
  return engine::print_model(built->model);
}

TEST(FormatCorpus, EveryRepositoryFileIsAFixedPointAndKeepsItsModel) {
  std::size_t formatted = 0, refused = 0, models = 0;
  for (const char* dir : {"tests", "examples", "rules", "fuzz"}) {
    const fs::path root = fs::path(KSMC_SOURCE_DIR) / dir;
    if (!fs::exists(root)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      const fs::path& p = entry.path();
      if (!entry.is_regular_file() || (p.extension() != ".mln" && p.extension() != ".db")) continue;
      const std::string text = read(p);
      const FileKind kind = kind_of_path(p.string());
      grammar::SourceManager sources;
      grammar::Diagnostics diags;
      auto once = format_source(p.string(), text, kind, {}, sources, diags);
      if (!once) {
        // Only files with syntax errors may be refused, never for changing the meaning.
        for (const auto& d : diags.sorted()) {
          EXPECT_EQ(d.message.find("formatting would change"), std::string::npos) << p;
        }
        ++refused;
        continue;
      }
      ++formatted;
      grammar::SourceManager s2;
      grammar::Diagnostics d2;
      auto twice = format_source(p.string(), *once, kind, {}, s2, d2);
      ASSERT_TRUE(twice) << p;
      EXPECT_EQ(*twice, *once) << "not idempotent: " << p;
      if (kind == FileKind::Mln) {
        auto before = normalized_model(p.string(), text);
        if (before) {
          ++models;
          EXPECT_EQ(normalized_model(p.string(), *once), before) << p;
        }
      }
    }
  }
  EXPECT_GT(formatted, 40u);
  EXPECT_GT(models, 20u);
  std::cout << formatted << " files formatted, " << refused << " refused (errors), " << models
            << " models compared\n";
}

}  // namespace
}  // namespace ksmc::format
