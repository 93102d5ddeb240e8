#include "cli/scene_dispatch.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ksmc::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScene = "ksmc-scene";

/// Where ksmc-scene may be, in order: beside this executable (build tree), then the install's
/// libexec folder relative to the bin folder (KSMC_LIBEXEC_FROM_BIN, set by CMake).
std::vector<fs::path> scene_candidates() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = self.parent_path();
  return {dir / kScene, (dir / KSMC_LIBEXEC_FROM_BIN / kScene).lexically_normal()};
}

}  // namespace

bool is_scene_command(int argc, char** argv) {
  return argc > 1 && std::string_view(argv[1]) == "scene";
}

int run_scene_executable(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  std::string searched;
  for (const fs::path& p : scene_candidates()) {
    if (::access(p.c_str(), X_OK) == 0) {
      ::execv(p.c_str(), args.data());
      print_error("ksmc scene",
                  "cannot run " + p.string() + ": " + std::string(std::strerror(errno)));
      return kBadInput;
    }
    searched += (searched.empty() ? "" : ", ") + p.string();
  }
  print_error("ksmc scene", "the scene commands are not installed: no executable " +
                                std::string(kScene) + " at " +
                                (searched.empty() ? "(cannot read /proc/self/exe)" : searched));
  return kBadInput;
}

void add_scene_dispatch(CLI::App& app, Runner& run, int argc, char** argv) {
  auto* cmd = app.add_subcommand("scene", "Table-top scenes: evidence and analysis");
  cmd->allow_extras();
  cmd->callback(
      [&run, argc, argv] { run = [argc, argv] { return run_scene_executable(argc, argv); }; });
}

}  // namespace ksmc::cli
