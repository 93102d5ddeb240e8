#pragma once
/// The boxes of a pose hypothesis drawn into the camera view (OpenCV): projected box edges,
/// coloured like the scene graph (false estimates red, objects with something hidden under them
/// cyan, others green), the table top grey, each box labelled with its constant, and the matched
/// image keypoints (yellow) joined to their projected model keypoints.

#include <span>
#include <string>

#include "scene/analysis/scene_graph.hpp"
#include "scene/model/scene.hpp"
#include "scene/render/graph_render.hpp"

namespace ksmc::scene {

/// Draws `poses` (table frame) over the scene's camera.image when it names one (relative to the
/// scene file), else over a white canvas of the camera's size, and writes a PNG to `path` (to a
/// temporary file beside it, then renamed). Throws RenderError (unreadable image, no camera,
/// cannot write).
void write_overlay(const Scene& scene, std::span<const Pose> poses, const SceneGraph& graph,
                   const std::string& path);

}  // namespace ksmc::scene
