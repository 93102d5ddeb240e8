#include "scene/analysis/scene_graph.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace ksmc::scene {
namespace {

std::string probability_text(const std::string& pred, const std::string& c, double p) {
  if (std::isnan(p)) return fmt::format("{}({})=n/a", pred, c);
  return fmt::format("{}({})={:.3f}", pred, c, p);
}

std::string decision_text(const SceneGraphNode& n) {
  std::vector<std::string> parts;
  if (n.false_estimate == Decision::Yes) parts.push_back("false estimate");
  if (n.hidden_below == Decision::Yes) parts.push_back("hidden object below");
  std::vector<std::string> open;
  if (n.false_estimate == Decision::Undecided) open.push_back("false");
  if (n.hidden_below == Decision::Undecided) open.push_back("hidden");
  if (!open.empty()) parts.push_back("undecided: " + fmt::format("{}", fmt::join(open, ", ")));
  if (parts.empty()) return "ok";
  return fmt::format("{}", fmt::join(parts, "; "));
}

}  // namespace

Decision decide(double p) {
  if (std::isnan(p)) return Decision::Unknown;
  if (p > 0.6) return Decision::Yes;
  if (p < 0.4) return Decision::No;
  return Decision::Undecided;
}

const char* decision_name(Decision d) {
  switch (d) {
    case Decision::No:
      return "no";
    case Decision::Undecided:
      return "undecided";
    case Decision::Yes:
      return "yes";
    case Decision::Unknown:
      return "unknown";
  }
  return "unknown";
}

SceneGraph build_scene_graph(const Scene& scene, const SceneEvidence& ev,
                             const SceneMarginals& marginals) {
  SceneGraph g;
  const std::size_t n = ev.num_bodies;
  for (std::size_t b = 0; b < n; ++b) {
    SceneGraphNode node;
    node.body = b;
    node.is_table = b == 0;
    if (b == 0) {
      node.id = scene.table.id;
      node.constant = scene.table.constant;
      node.cls = "table";
    } else {
      const auto& o = scene.objects.at(b - 1);
      node.id = o.id;
      node.constant = o.constant;
      node.cls = o.cls;
    }
    node.stable = ev.stable[b] != 0;
    node.hover = ev.hover[b] != 0;
    node.p_false = marginals.get(b, "false");
    node.p_hidden = marginals.get(b, "hidden");
    node.false_estimate = decide(node.p_false);
    node.hidden_below = decide(node.p_hidden);
    g.nodes.push_back(std::move(node));
  }
  std::vector<SceneGraphEdge> contacts, intersections;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (ev.at(ev.intersect, a, b))
        intersections.push_back({SceneGraphEdge::Kind::Intersect, a, b});
      if (!ev.at(ev.contact, a, b)) continue;
      const bool both_stable = ev.stable[a] && ev.stable[b];
      // Rule r10: stable(o1) ^ stable(o2) ^ contact(o1,o2) ^ higher(o1,o2): o2 supports o1.
      if (both_stable && ev.at(ev.higher, b, a))
        g.edges.push_back({SceneGraphEdge::Kind::Support, a, b});
      else if (both_stable && ev.at(ev.higher, a, b))
        g.edges.push_back({SceneGraphEdge::Kind::Support, b, a});
      else
        contacts.push_back({SceneGraphEdge::Kind::Contact, a, b});
    }
  }
  g.edges.insert(g.edges.end(), contacts.begin(), contacts.end());
  g.edges.insert(g.edges.end(), intersections.begin(), intersections.end());
  return g;
}

std::vector<std::string> evidence_changes(const Scene& scene, const SceneEvidence& before,
                                          const SceneEvidence& after) {
  std::vector<std::string> out;
  if (before.num_bodies != after.num_bodies) return {"(different numbers of bodies)"};
  const std::size_t n = before.num_bodies;
  auto name = [&](std::size_t b) {
    return b == 0 ? scene.table.constant : scene.objects.at(b - 1).constant;
  };
  auto note = [&](bool was, bool is, const std::string& atom) {
    if (was != is) out.push_back((is ? "+" : "-") + atom);
  };
  for (std::size_t b = 0; b < n; ++b) {
    note(before.stable[b], after.stable[b], "stable(" + name(b) + ")");
    note(before.hover[b], after.hover[b], "hover(" + name(b) + ")");
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const std::string args = "(" + name(a) + "," + name(b) + ")";
      if (a < b) {
        note(before.at(before.contact, a, b), after.at(after.contact, a, b), "contact" + args);
        note(before.at(before.intersect, a, b), after.at(after.intersect, a, b),
             "intersect" + args);
      }
      if (a != b)
        note(before.at(before.higher, a, b), after.at(after.higher, a, b), "higher" + args);
    }
  return out;
}

std::string format_scene_graph(const SceneGraph& g) {
  std::string out = "objects (decisions: > 0.6 yes, < 0.4 no, else undecided):\n";
  std::size_t width = 0;
  std::vector<std::string> probs;
  for (const auto& node : g.nodes) {
    if (node.is_table) {
      probs.emplace_back();
      continue;
    }
    probs.push_back(probability_text("false", node.constant, node.p_false) + ", " +
                    probability_text("hidden", node.constant, node.p_hidden));
    width = std::max(width, probs.back().size());
  }
  for (const auto& node : g.nodes) {
    if (node.is_table) continue;
    std::string label = node.cls.empty() ? "" : "(" + node.cls + ")";
    if (node.id != node.constant) label = "id " + node.id + (label.empty() ? "" : " ") + label;
    out +=
        fmt::format("  {:<{}}  {:<12} {}\n", probs[node.body], width, label, decision_text(node));
  }
  out += "scene graph:\n";
  auto name = [&](std::size_t b) { return g.nodes[b].constant; };
  for (const auto& e : g.edges) {
    switch (e.kind) {
      case SceneGraphEdge::Kind::Support:
        out += fmt::format("  {} -> {}   stable support\n", name(e.from), name(e.to));
        break;
      case SceneGraphEdge::Kind::Contact:
        out += fmt::format("  {} -- {}   unstable contact\n", name(e.from), name(e.to));
        break;
      case SceneGraphEdge::Kind::Intersect:
        out += fmt::format("  {} xx {}   intersection\n", name(e.from), name(e.to));
        break;
    }
  }
  for (const auto& node : g.nodes)
    if (node.hover) out += fmt::format("  {}        hovers (no contact)\n", node.constant);
  for (const auto& node : g.nodes)
    if (!node.is_table && !node.stable)
      out += fmt::format("  {}        unstable pose\n", node.constant);
  return out;
}

}  // namespace ksmc::scene
