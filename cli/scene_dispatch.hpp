#pragma once
/// `ksmc scene ...` in the ksmc executable: the scene commands live in a second executable,
/// ksmc-scene, so that the MLN commands start without loading OpenCV, FCL and Graphviz
/// (docs/startup.md). ksmc finds it next to itself (the build tree), or in the libexec folder of
/// an installation (bin/../libexec/ksmc), and replaces itself with it (execv, same arguments).

#include "cli/common.hpp"

namespace ksmc::cli {

/// True when argv[1] is `scene`.
bool is_scene_command(int argc, char** argv);

/// Runs ksmc-scene with argv (argv[0] kept). Returns only when that fails: kBadInput after
/// "ksmc scene: error: ..." naming the places searched.
int run_scene_executable(int argc, char** argv);

/// Registers `scene` in the app for `ksmc --help` (with the same description as ksmc-scene's);
/// when chosen it runs ksmc-scene with argv.
void add_scene_dispatch(CLI::App& app, Runner& run, int argc, char** argv);

}  // namespace ksmc::cli
