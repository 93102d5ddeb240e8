// SCAFFOLD: replaced by the ground command's implementation.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace ksmc::cli {

void add_ground_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("ground", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&run] {
    run = [] {
      std::cerr << "ksmc ground: not implemented yet\n";
      return kBadInput;
    };
  });
}

}  // namespace ksmc::cli
