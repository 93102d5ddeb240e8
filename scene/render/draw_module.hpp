#pragma once
/// The pictures as a module that the scene commands load only when they draw one
/// (docs/startup.md): the scene graph rendered by Graphviz, the overlay over the camera view and
/// the line plots (OpenCV drawing, PNG with stb). Linking them into ksmc-scene made every scene
/// command load OpenCV, Graphviz and their 25 libraries at start; `scene analyze` without
/// `--graph`/`--overlay` draws nothing. The module is `ksmc-scene-draw.so` beside the
/// executable; its one exported symbol returns the table below.

#include <span>
#include <string>
#include <vector>

#include "scene/analysis/scene_graph.hpp"
#include "scene/model/scene.hpp"
#include "scene/render/plot.hpp"

namespace ksmc::scene {

/// Changes whenever DrawFunctions or a type it passes changes layout.
inline constexpr int kDrawModuleVersion = 1;

struct DrawFunctions {
  int version = kDrawModuleVersion;
  /// sizeof(Scene) and sizeof(SceneGraph) as the module was compiled: a module from another
  /// build of the project is refused instead of misreading them.
  std::size_t scene_size = sizeof(Scene);
  std::size_t graph_size = sizeof(SceneGraph);
  /// graph_render.hpp render_dot.
  void (*render_dot)(const std::string& dot, const std::string& path,
                     const std::string& format) = nullptr;
  /// overlay.hpp write_overlay.
  void (*write_overlay)(const Scene& scene, std::span<const Pose> poses, const SceneGraph& graph,
                        const std::string& path) = nullptr;
  /// plot.hpp plot_png.
  std::vector<unsigned char> (*plot_png)(const LinePlot& plot) = nullptr;
};

/// The module's file name and its entry point (extern "C", returns a DrawFunctions*).
inline constexpr const char* kDrawModuleFile = "ksmc-scene-draw.so";
inline constexpr const char* kDrawEntryPoint = "ksmc_scene_draw_functions";

}  // namespace ksmc::scene
