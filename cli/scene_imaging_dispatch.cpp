// ksmc-scene's stand-ins for `scene model`, `scene render` and `scene detect`: they run
// ksmc-scene-imaging (beside ksmc-scene, in the build tree and in an installation) with the
// same arguments, so that only these commands load OpenCV's features, FLANN and calib3d.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

#include "cli/scene_imaging.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kImagingCommands[] = {"model", "render", "detect"};

/// Transparent huge pages for glibc's malloc (glibc 2.35 and later; older ones ignore the
/// tunable), unless GLIBC_TUNABLES says otherwise. The image commands allocate image pyramids
/// and databases of tens of megabytes; with 4 KB pages a third of `scene detect`'s time went to
/// page faults (docs/scene-detect.md "Time").
void ask_for_huge_pages() {
  constexpr std::string_view kTunable = "glibc.malloc.hugetlb";
  const char* set = std::getenv("GLIBC_TUNABLES");
  const std::string now = set == nullptr ? "" : set;
  if (now.find(kTunable) != std::string::npos) return;
  const std::string value = (now.empty() ? "" : now + ":") + std::string(kTunable) + "=1";
  ::setenv("GLIBC_TUNABLES", value.c_str(), 1);
}

}  // namespace

bool is_scene_imaging_command(int argc, char** argv) {
  if (argc < 3 || std::string_view(argv[1]) != "scene") return false;
  for (const char* name : kImagingCommands)
    if (std::string_view(argv[2]) == name) return true;
  return false;
}

int run_scene_imaging_executable(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path exe = self.parent_path() / "ksmc-scene-imaging";
  if (ec || ::access(exe.c_str(), X_OK) != 0) {
    print_error("ksmc scene", "the image commands are not installed: no executable " +
                                  (ec ? std::string("ksmc-scene-imaging") : exe.string()));
    return kBadInput;
  }
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  ask_for_huge_pages();
  ::execv(exe.c_str(), args.data());
  print_error("ksmc scene", "cannot run " + exe.string() + ": " + std::strerror(errno));
  return kBadInput;
}

void add_scene_imaging_dispatch(CLI::App& scene_app, Runner& run) {
  static const std::pair<const char*, const char*> kCommands[] = {
      {"model", "Build an object database (boxes, face textures, SIFT keypoints) from images"},
      {"render", "Render a scene's textured boxes into its cameras (stereo pair or RGB-D)"},
      {"detect",
       "Estimate object poses from stereo or RGB-D images (SIFT, the paper's "
       "Algorithm 1) and write a scene file"}};
  for (const auto& [name, what] : kCommands) {
    auto* cmd = scene_app.add_subcommand(name, what);
    cmd->prefix_command();
    cmd->set_help_flag();
    // Never chosen: main() hands these commands to ksmc-scene-imaging before parsing
    // (is_scene_imaging_command); registered for `ksmc scene --help`.
    cmd->callback([&run] { run = [] { return static_cast<int>(kBadInput); }; });
  }
}

}  // namespace ksmc::cli
