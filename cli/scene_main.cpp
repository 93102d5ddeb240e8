// ksmc-scene: the `ksmc scene ...` commands, run by `ksmc` (cli/scene_dispatch.cpp) with the same
// arguments, `scene` first. It links the scene libraries (OpenCV, FCL, Graphviz); ksmc does not.
#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/run_app.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  CLI::App app{kAppDescription};
  Runner run;
  add_scene_command(app, run);
  return run_app(app, run, argc, argv);
}
