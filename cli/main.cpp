// ksmc: Markov logic networks and knowledge-supervised MCMC for table-top scenes.
// This executable holds the MLN commands only; `ksmc scene ...` runs the ksmc-scene executable
// (cli/scene_dispatch.cpp, docs/startup.md), so check/ground/infer/learn load no OpenCV, FCL or
// Graphviz.
#include "cli/commands.hpp"
#include "cli/run_app.hpp"
#include "cli/scene_dispatch.hpp"

int main(int argc, char** argv) {
  using namespace ksmc::cli;
  if (is_scene_command(argc, argv)) return run_scene_executable(argc, argv);
  return run_main(
      [argc, argv](CLI::App& app, Runner& run) {
        add_check_command(app, run);
        add_ground_command(app, run);
        add_infer_command(app, run);
        add_learn_command(app, run);
        add_fmt_command(app, run);
        add_lsp_command(app, run);
        add_scene_dispatch(app, run, argc, argv);
      },
      argc, argv);
}
