#pragma once
/// The scene graph of the paper's result figures: bodies (table and objects) as nodes, stable
/// support as arrows from supporter to supported, unstable contact as undirected lines, and the
/// query marginals with the paper's decisions (section "Inference": v > 0.6 true, v < 0.4 false,
/// otherwise undecided). False estimates are drawn red, objects with something hidden under them
/// cyan.

#include <cstdint>
#include <string>
#include <vector>

#include "scene/analysis/marginals.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

enum class Decision : std::uint8_t { No, Undecided, Yes, Unknown };

/// The paper's thresholds: > 0.6 Yes, < 0.4 No, else Undecided; NaN gives Unknown.
[[nodiscard]] Decision decide(double probability);
[[nodiscard]] const char* decision_name(Decision d);  ///< "yes", "no", "undecided", "unknown"

struct SceneGraphNode {
  std::size_t body = 0;  ///< 0 = table, i + 1 = objects[i]
  std::string id;        ///< as in the scene file
  std::string constant;  ///< MLN constant
  std::string cls;       ///< object class ("table" for the table)
  bool is_table = false;
  bool stable = false;
  bool hover = false;
  double p_false = 0, p_hidden = 0;  ///< NaN when the rules have no such query predicate
  Decision false_estimate = Decision::Unknown;
  Decision hidden_below = Decision::Unknown;
};

struct SceneGraphEdge {
  enum class Kind : std::uint8_t {
    Support,    ///< from supporter to supported: stable both, contact, supported higher
    Contact,    ///< unstable contact (undirected)
    Intersect,  ///< interpenetration (undirected)
  };
  Kind kind = Kind::Contact;
  std::size_t from = 0, to = 0;  ///< node indices (= bodies)
};

struct SceneGraph {
  std::vector<SceneGraphNode> nodes;  ///< indexed by body
  std::vector<SceneGraphEdge> edges;  ///< supports first, then contacts, then intersections
};

/// Builds the graph of `evidence` with the marginals' `false` and `hidden` values.
[[nodiscard]] SceneGraph build_scene_graph(const Scene& scene, const SceneEvidence& evidence,
                                           const SceneMarginals& marginals);

/// The facts on which two scene graphs differ, as "+pred(args)" (true only in `after`) and
/// "-pred(args)" (true only in `before`); symmetric relations once per pair.
[[nodiscard]] std::vector<std::string> evidence_changes(const Scene& scene,
                                                        const SceneEvidence& before,
                                                        const SceneEvidence& after);

/// The text form: one object a line in the paper's form `false(6)=0.917, hidden(6)=0.417` with
/// the decision, then the edges.
[[nodiscard]] std::string format_scene_graph(const SceneGraph& graph);

}  // namespace ksmc::scene
