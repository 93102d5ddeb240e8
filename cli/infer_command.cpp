// SCAFFOLD: replaced by the infer command's implementation.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace ksmc::cli {

void add_infer_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("infer", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&run] {
    run = [] {
      std::cerr << "ksmc infer: not implemented yet\n";
      return kBadInput;
    };
  });
}

}  // namespace ksmc::cli
