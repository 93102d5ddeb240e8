#pragma once
/// The scene graph as a picture (paper, result figures): Graphviz DOT text, and rendering to SVG
/// or PNG with the Graphviz library (dot layout). Stable support: arrows from supporter to
/// supported; unstable contact: undirected lines; intersection: dashed red lines; false estimates
/// red, objects with something hidden under them cyan, undecided ones with a dashed outline.

#include <stdexcept>
#include <string>

#include "scene/analysis/scene_graph.hpp"

namespace ksmc::scene {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The graph in the DOT language.
[[nodiscard]] std::string scene_graph_dot(const SceneGraph& graph);

/// Renders DOT text to `path` in `format` ("svg" or "png") with Graphviz. The file is written to a
/// temporary path beside `path` and renamed, so a failed render leaves nothing behind. Throws
/// RenderError.
void render_dot(const std::string& dot, const std::string& path, const std::string& format);

}  // namespace ksmc::scene
