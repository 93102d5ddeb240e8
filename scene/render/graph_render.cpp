#include "scene/render/graph_render.hpp"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

namespace ksmc::scene {
namespace {

/// DOT string literal.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

std::string node_label(const SceneGraphNode& n) {
  if (n.is_table) return n.constant + "\n(table)";
  std::string label = n.constant;
  if (!n.cls.empty()) label += "\n" + n.cls;
  auto pct = [](double p) { return std::isnan(p) ? std::string("n/a") : fmt::format("{:.2f}", p); };
  label += "\nfalse " + pct(n.p_false) + "  hidden " + pct(n.p_hidden);
  return label;
}

}  // namespace

std::string scene_graph_dot(const SceneGraph& g) {
  std::string out = "digraph scene {\n";
  out += "  graph [rankdir=BT, fontname=\"Helvetica\"];\n";
  out += "  node [shape=box, style=\"rounded,filled\", fillcolor=white, fontname=\"Helvetica\"];\n";
  for (const auto& n : g.nodes) {
    std::string attrs = "label=" + quoted(node_label(n));
    if (n.is_table) {
      attrs += ", shape=box, style=filled, fillcolor=\"#dddddd\"";
    } else if (n.false_estimate == Decision::Yes) {
      attrs += ", fillcolor=\"#ff6060\", color=red";
    } else if (n.hidden_below == Decision::Yes) {
      attrs += ", fillcolor=cyan, color=\"#008b8b\"";
    } else if (n.false_estimate == Decision::Undecided || n.hidden_below == Decision::Undecided) {
      attrs += ", style=\"rounded,filled,dashed\"";
    }
    out += fmt::format("  n{} [{}];\n", n.body, attrs);
  }
  for (const auto& e : g.edges) {
    switch (e.kind) {
      case SceneGraphEdge::Kind::Support:
        out += fmt::format("  n{} -> n{};\n", e.from, e.to);
        break;
      case SceneGraphEdge::Kind::Contact:
        out += fmt::format("  n{} -> n{} [dir=none, constraint=false];\n", e.from, e.to);
        break;
      case SceneGraphEdge::Kind::Intersect:
        out += fmt::format("  n{} -> n{} [dir=none, style=dashed, color=red, constraint=false];\n",
                           e.from, e.to);
        break;
    }
  }
  return out + "}\n";
}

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
