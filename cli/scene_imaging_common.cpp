// The `scene` app of ksmc-scene-imaging, and the output-folder helpers its commands share.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <random>

#include "cli/scene_imaging.hpp"

namespace ksmc::cli {

namespace fs = std::filesystem;

void add_scene_imaging_commands(CLI::App& app, Runner& run) {
  auto* scene_app = app.add_subcommand("scene", "Table-top scenes: images and object databases");
  scene_app->require_subcommand(1);
  add_scene_model_command(*scene_app, run);
  add_scene_render_command(*scene_app, run);
  add_scene_detect_command(*scene_app, run);
}

std::string write_folder(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files) {
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec);
  std::random_device rd;
  fs::path tmp;
  for (int i = 0; i < 100 && tmp.empty(); ++i) {
    fs::path candidate =
        target.parent_path() / fmt::format(".{}.tmp-{:08x}", target.filename().string(), rd());
    if (fs::create_directory(candidate, ec)) tmp = candidate;
  }
  if (tmp.empty()) return dir + ": cannot create a temporary folder beside it";
  auto fail = [&](const std::string& why) {
    fs::remove_all(tmp, ec);
    return why;
  };
  for (const auto& [name, bytes] : files) {
    std::ofstream f(tmp / name, std::ios::binary);
    f << bytes;
    f.close();
    if (!f) return fail(dir + ": cannot write " + name);
  }
  if (fs::exists(target, ec)) fs::remove(target, ec);  // an empty folder (check_new_folder)
  fs::rename(tmp, target, ec);
  if (ec) return fail(dir + ": cannot rename the temporary folder: " + ec.message());
  return {};
}

}  // namespace ksmc::cli
