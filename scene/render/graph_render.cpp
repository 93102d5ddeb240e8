#include "scene/render/graph_render.hpp"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace ksmc::scene {

namespace {

// One Graphviz context for the whole process, never freed. Graphviz 2.42's text layout keeps
// font names between calls in a cache that outlives a context: after gvFreeContext the next
// context's layout reads the freed names (heap-use-after-free in textspan_size, found by
// scripts/sanitize.sh when one process renders twice, as the tests do). The context holds no
// state of ours; layouts are not thread-safe in Graphviz either way.
GVC_t* graphviz_context() {
  static GVC_t* const context = gvContext();
  return context;
}

}  // namespace

void render_dot(const std::string& dot, const std::string& path, const std::string& format) {
  if (format != "svg" && format != "png")
    throw RenderError("graph format '" + format + "' is not supported (use .dot, .svg or .png)");
  const std::filesystem::path target(path);
  std::filesystem::path tmp = target;
  tmp += ".tmp-render";
  GVC_t* gvc = graphviz_context();
  if (gvc == nullptr) throw RenderError("cannot create a Graphviz context");
  Agraph_t* graph = agmemread(dot.c_str());
  if (graph == nullptr) throw RenderError("Graphviz could not read the generated graph");
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph_guard(graph, agclose);
  if (gvLayout(gvc, graph, "dot") != 0) throw RenderError("Graphviz layout failed");
  const int rc = gvRenderFilename(gvc, graph, format.c_str(), tmp.c_str());
  gvFreeLayout(gvc, graph);
  std::error_code ec;
  if (rc != 0) {
    std::filesystem::remove(tmp, ec);
    throw RenderError("Graphviz could not render " + format + " to " + path);
  }
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RenderError("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace ksmc::scene
