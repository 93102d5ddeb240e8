// SCAFFOLD: replaced by the scene command's implementation.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace ksmc::cli {

void add_scene_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("scene", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&run] {
    run = [] {
      std::cerr << "ksmc scene: not implemented yet\n";
      return kBadInput;
    };
  });
}

}  // namespace ksmc::cli
