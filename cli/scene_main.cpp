// ksmc-scene: the `ksmc scene ...` commands, run by `ksmc` (cli/scene_dispatch.cpp) with the same
// arguments, `scene` first. It links the scene libraries (FCL; the pictures module loads OpenCV and
// Graphviz); ksmc does not. `scene model|render|detect` run ksmc-scene-imaging instead
// (cli/scene_imaging_dispatch.cpp).
#include "cli/commands.hpp"
#include "cli/run_app.hpp"
#include "cli/scene_imaging.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  if (is_scene_imaging_command(argc, argv)) return run_scene_imaging_executable(argc, argv);
  return run_main([](CLI::App& app, Runner& run) { add_scene_command(app, run); }, argc, argv);
}
