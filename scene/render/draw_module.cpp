// The entry point of ksmc-scene-draw.so (draw_module.hpp).
#include "scene/render/draw_module.hpp"

#include "scene/render/graph_render.hpp"
#include "scene/render/overlay.hpp"

namespace {

ksmc::scene::DrawFunctions make_table() {
  ksmc::scene::DrawFunctions t;
  t.render_dot = &ksmc::scene::render_dot;
  t.write_overlay = &ksmc::scene::write_overlay;
  t.plot_png = &ksmc::scene::plot_png;
  return t;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const ksmc::scene::DrawFunctions*
ksmc_scene_draw_functions() {
  static const ksmc::scene::DrawFunctions table = make_table();
  return &table;
}
