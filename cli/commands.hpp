#pragma once
/// Each subcommand registers itself on the app and sets `run` when chosen.

#include "cli/common.hpp"

namespace ksmc::cli {

void add_check_command(CLI::App& app, Runner& run);
void add_ground_command(CLI::App& app, Runner& run);
void add_infer_command(CLI::App& app, Runner& run);
void add_learn_command(CLI::App& app, Runner& run);
void add_scene_command(CLI::App& app, Runner& run);
/// `fmt` (cli/fmt_command.cpp) and `lsp` (cli/lsp_command.cpp).
void add_fmt_command(CLI::App& app, Runner& run);
void add_lsp_command(CLI::App& app, Runner& run);
/// `scene analyze` (cli/scene_analyze_command.cpp), registered by add_scene_command on its
/// `scene` subcommand.
void add_scene_analyze_command(CLI::App& scene, Runner& run);
/// `scene synth` and `scene eval` (cli/scene_synth_command.cpp, cli/scene_eval_command.cpp),
/// registered by add_scene_command.
void add_scene_synth_command(CLI::App& scene, Runner& run);
void add_scene_eval_command(CLI::App& scene, Runner& run);
/// `scene import-bop` (cli/scene_import_bop_command.cpp), registered by add_scene_command.
void add_scene_import_bop_command(CLI::App& scene, Runner& run);

/// Rewrites Alchemy-style single-dash long flags (`-ms`, `-maxSteps`) for `infer` and `learn`
/// (`-ne`, `-d`) so CLI11 can parse them; other commands' arguments pass unchanged.
/// (cli/alchemy_flags.cpp)
std::vector<std::string> normalize_arguments(std::vector<std::string> args);

}  // namespace ksmc::cli
