#pragma once
/// `ksmc scene model`, `scene render` and `scene detect` (issue #15, docs/scene-detect.md) run in
/// their own executable, ksmc-scene-imaging, which links OpenCV's SIFT, matching and
/// triangulation (scene/imaging): the other scene commands keep starting without OpenCV
/// (docs/startup.md). ksmc-scene registers the three names and runs ksmc-scene-imaging with the
/// same arguments.

#include <string>
#include <utility>
#include <vector>

#include "cli/common.hpp"

namespace ksmc::cli {

/// In ksmc-scene: `model`, `render`, `detect` on the `scene` app, each running
/// ksmc-scene-imaging (cli/scene_imaging_dispatch.cpp).
void add_scene_imaging_dispatch(CLI::App& scene_app, Runner& run);
/// True for `scene model|render|detect ...` (argv[1], argv[2]).
bool is_scene_imaging_command(int argc, char** argv);
/// Replaces the process by ksmc-scene-imaging with the same arguments; returns only on failure
/// (kBadInput, after printing why).
int run_scene_imaging_executable(int argc, char** argv);

/// In ksmc-scene-imaging: the `scene` app with the three commands.
void add_scene_imaging_commands(CLI::App& app, Runner& run);
void add_scene_model_command(CLI::App& scene_app, Runner& run);
void add_scene_render_command(CLI::App& scene_app, Runner& run);
void add_scene_detect_command(CLI::App& scene_app, Runner& run);

/// Writes the files (name, bytes) into a fresh temporary folder beside `dir`, then renames it to
/// `dir` (replacing an empty folder): nothing is left behind on failure. Error or empty.
std::string write_folder(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace ksmc::cli
