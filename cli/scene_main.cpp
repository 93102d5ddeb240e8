// ksmc-scene: the `ksmc scene ...` commands, run by `ksmc` (cli/scene_dispatch.cpp) with the same
// arguments, `scene` first. It links the scene libraries (FCL; the pictures module loads OpenCV and
// Graphviz); ksmc does not.
#include "cli/commands.hpp"
#include "cli/run_app.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  return run_main([](CLI::App& app, Runner& run) { add_scene_command(app, run); }, argc, argv);
}
