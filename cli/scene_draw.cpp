#include "cli/scene_draw.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <string>

#include "scene/render/graph_render.hpp"

namespace ksmc::cli {
namespace {

std::filesystem::path module_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw scene::RenderError("cannot find the picture module: /proc/self/exe: " + ec.message());
  return exe.parent_path() / scene::kDrawModuleFile;
}

}  // namespace

const scene::DrawFunctions& load_draw_module() {
  const std::string path = module_path().string();
  // dlopen counts references: loading again returns the same handle, so this is cheap after the
  // first call and the handle is never closed.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw scene::RenderError("cannot load the picture module " + path + ": " +
                             (why != nullptr ? why : "unknown reason"));
  }
  using Entry = const scene::DrawFunctions* (*)();
  auto* entry = reinterpret_cast<Entry>(dlsym(handle, scene::kDrawEntryPoint));
  const scene::DrawFunctions* table = entry != nullptr ? entry() : nullptr;
  const scene::DrawFunctions expected;
  if (table == nullptr || table->version != expected.version ||
      table->scene_size != expected.scene_size || table->graph_size != expected.graph_size ||
      table->render_dot == nullptr || table->write_overlay == nullptr || table->plot_png == nullptr)
    throw scene::RenderError("the picture module " + path +
                             " is from another build of ksmc; reinstall or rebuild it");
  return *table;
}

}  // namespace ksmc::cli
