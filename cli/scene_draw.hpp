#pragma once
// Loads the picture module ksmc-scene-draw.so (scene/render/draw_module.hpp) from the folder of
// the running executable, the first time a scene command draws something.

#include "scene/render/draw_module.hpp"

namespace ksmc::cli {

/// The module's functions. Throws scene::RenderError naming the file and the loader's reason
/// when the module is missing, unreadable or from another build. The module stays loaded until
/// the process exits (Graphviz keeps a context in it).
[[nodiscard]] const scene::DrawFunctions& load_draw_module();

}  // namespace ksmc::cli
