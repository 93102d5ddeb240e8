#pragma once
/// `--dialect` of check, ground, infer and learn: named, or detected from the model file.

#include <string>
#include <string_view>

#include "grammar/parse.hpp"

namespace CLI {
class App;
}

namespace ksmc::cli {

/// Registers `--dialect alchemy|pracmln|tuffy|lomrf|rockit` (default: detected) on `cmd`.
void add_dialect_option(CLI::App& cmd, std::string& dialect);

/// The dialect named by `name`; when `name` is empty, the one grammar::detect_dialect finds in
/// `model_path` (a note on stderr says which and why), else Alchemy.
grammar::Dialect resolve_dialect(std::string_view command, const std::string& name,
                                 const std::string& model_path);

}  // namespace ksmc::cli
