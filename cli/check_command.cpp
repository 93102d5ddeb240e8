// SCAFFOLD: replaced by the check command's implementation.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace ksmc::cli {

void add_check_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("check", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&run] {
    run = [] {
      std::cerr << "ksmc check: not implemented yet\n";
      return kBadInput;
    };
  });
}

}  // namespace ksmc::cli
