// ksmc-scene-imaging: `ksmc scene model|render|detect`, run by ksmc-scene with the same
// arguments (cli/scene_imaging_dispatch.cpp). It links scene/imaging (OpenCV SIFT, FLANN,
// calib3d); ksmc-scene does not.
#include "cli/run_app.hpp"
#include "cli/scene_imaging.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  return run_main([](CLI::App& app, Runner& run) { add_scene_imaging_commands(app, run); }, argc,
                  argv);
}
