#pragma once
/// Reading and writing scene files (../shared/SCENE_FORMAT.md) with nlohmann/json. Every error
/// names the file and the JSON path: `scene.json: objects[3].pose.q_wxyz: expected 4 numbers, got
/// 3`.

#include <stdexcept>
#include <string>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a scene file; poses are converted into the table frame. Throws SceneError.
Scene load_scene(const std::string& path);
/// Same from text; `name` is used in messages and to resolve relative paths.
Scene parse_scene(const std::string& json_text, const std::string& name);
/// Writes a scene (poses in the table frame, `"frame": "table"`) as JSON text.
std::string scene_to_json(const Scene& scene);

}  // namespace ksmc::scene
