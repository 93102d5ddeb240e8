// ksmc: Markov logic networks and knowledge-supervised MCMC for table-top scenes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  CLI::App app{"ksmc: Markov logic networks and knowledge-supervised MCMC for table-top scenes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ksmc 0.1.0");
  Runner run;
  add_check_command(app, run);
  add_ground_command(app, run);
  add_infer_command(app, run);
  add_scene_command(app, run);

  std::vector<std::string> args(argv + 1, argv + argc);
  args = normalize_arguments(std::move(args));
  std::reverse(args.begin(), args.end());  // CLI11 takes them reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }
  install_interrupt_handler();
  return run ? run() : kBadInput;
}
