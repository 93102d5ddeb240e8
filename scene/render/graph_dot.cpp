// The scene graph as DOT text (no Graphviz: the text is what the Graphviz module reads).
#include "scene/render/graph_render.hpp"

#include <cmath>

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

}  // namespace ksmc::scene
