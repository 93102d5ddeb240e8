// SCAFFOLD: replaced by the scene analyze command.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace ksmc::cli {

void add_scene_analyze_command(CLI::App& scene, Runner& run) {
  auto* cmd = scene.add_subcommand("analyze", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&run] {
    run = [] {
      std::cerr << "ksmc scene analyze: not implemented yet\n";
      return kBadInput;
    };
  });
}

}  // namespace ksmc::cli
