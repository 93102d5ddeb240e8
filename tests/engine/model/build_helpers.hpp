#pragma once
/// build_model on an AST made with ast_helpers.hpp, with its diagnostics as comparable lines.

#include <optional>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "tests/engine/model/ast_helpers.hpp"

namespace ksmc::test {

/// Each diagnostic as "L:C: error|warning: message", each note as "  L:C: note: message".
inline std::vector<std::string> lines_of(const grammar::Diagnostics& diags) {
  std::vector<std::string> out;
  for (const auto& d : diags.sorted()) {
    out.push_back(std::to_string(d.loc.line) + ":" + std::to_string(d.loc.col) +
                  (d.severity == grammar::Severity::Error ? ": error: " : ": warning: ") +
                  d.message);
    for (const auto& n : d.notes) {
      out.push_back("  " + std::to_string(n.loc.line) + ":" + std::to_string(n.loc.col) +
                    ": note: " + n.message);
    }
  }
  return out;
}

struct BuildResult {
  std::optional<engine::BuiltModel> built;
  std::vector<std::string> diags;
};

inline BuildResult build_with(const MlnBuilder& m,
                              const std::vector<grammar::ast::DbFile>& evidence,
                              const engine::BuildOptions& options,
                              const grammar::WarningOptions& warnings) {
  grammar::Diagnostics diags(warnings);
  BuildResult r;
  r.built = engine::build_model(m.file, evidence, diags, options);
  r.diags = lines_of(diags);
  return r;
}

}  // namespace ksmc::test
