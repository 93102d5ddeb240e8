// SCAFFOLD: replaced by the infer command's Alchemy flag translation.
#include "cli/commands.hpp"

namespace ksmc::cli {
std::vector<std::string> normalize_arguments(std::vector<std::string> args) { return args; }
}  // namespace ksmc::cli
