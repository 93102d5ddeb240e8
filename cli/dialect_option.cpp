#include "cli/dialect_option.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "cli/common.hpp"
#include "fmt/format.h"
#include "grammar/dialect.hpp"

namespace ksmc::cli {

void add_dialect_option(CLI::App& cmd, std::string& dialect) {
  cmd.add_option("--dialect", dialect,
                 "The system the model was written for: alchemy, pracmln (v binds tighter than "
                 "^), tuffy, lomrf or rockit (docs/dialects.md); default: detected from the "
                 "model, else alchemy")
      ->check(CLI::IsMember({"alchemy", "pracmln", "tuffy", "lomrf", "rockit"}));
}

grammar::Dialect resolve_dialect(std::string_view command, const std::string& name,
                                 const std::string& model_path) {
  if (!name.empty()) return grammar::dialect_from_name(name).value_or(grammar::Dialect::Alchemy);
  std::ifstream in(model_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  auto found = grammar::detect_dialect(content);
  if (!found) return grammar::Dialect::Alchemy;
  const auto line =
      1 + std::count(content.begin(), content.begin() + static_cast<std::ptrdiff_t>(found->offset),
                     '\n');
  print_note(command,
             fmt::format("reading {} as {} ({} at line {}); --dialect chooses another", model_path,
                         grammar::dialect_name(found->dialect), found->construct, line));
  return found->dialect;
}

}  // namespace ksmc::cli
