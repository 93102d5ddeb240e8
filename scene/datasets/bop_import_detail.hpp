#pragma once
/// Internal to scene/bop_import*.cpp: the BOP files read into typed values, every error located
/// (`scene_gt.json: 12[0].cam_R_m2c: expected 9 numbers, got 8`). Units as in BOP (mm).

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "scene/model/json_read.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene::bop {

using detail::json;
using detail::JsonReader;

/// One entry of scene_gt.json for the image.
struct Instance {
  std::size_t index = 0;  ///< position in the image's list: the ground-truth instance id
  long long obj_id = 0;
  Eigen::Matrix3d R_m2c = Eigen::Matrix3d::Identity();  ///< orthonormalized
  Eigen::Vector3d t_m2c_mm = Eigen::Vector3d::Zero();
  std::string path;  ///< JSON path of the entry, e.g. `12[0]`
};

/// The bounding box of a model in its own frame (models_info.json), mm.
struct ModelBox {
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();
  double diameter_mm = 0;  ///< 0 when absent
  bool continuous_symmetry = false;
};

/// scene_camera.json for the image (and camera.json).
struct ImageCamera {
  std::optional<Eigen::Matrix3d> K;
  int width = 0, height = 0;  ///< 0 when the file does not say
  std::optional<Pose> T_c_w;  ///< from cam_R_w2c / cam_t_w2c, translation in metres
  std::string path;           ///< JSON path of the image's entry
};

/// The key of `root` (an object keyed by image id) that names `wanted`: the same string, or the
/// same number ("000012" and "12"). Empty `wanted`: the only key. Throws SceneError.
std::string find_image(const JsonReader& r, const json& root, const std::string& wanted);

/// The instances of image `key` in scene_gt.json.
std::vector<Instance> read_instances(const JsonReader& r, const json& root, const std::string& key);

/// The box of model `obj_id` in models_info.json; nullopt when the model is not in the file.
/// Throws SceneError when the entry lacks what a box needs.
std::optional<ModelBox> read_model(const JsonReader& r, const json& root, long long obj_id);

/// scene_camera.json for image `key`.
ImageCamera read_image_camera(const JsonReader& r, const json& root, const std::string& key);

/// The dataset's camera.json: width, height, and K when fx, fy, cx, cy are all there.
ImageCamera read_dataset_camera(const JsonReader& r, const json& root);

/// visib_fract per instance from scene_gt_info.json (nullopt where the entry has none); the
/// list must have `count` entries.
std::vector<std::optional<double>> read_visibility(const JsonReader& r, const json& root,
                                                   const std::string& key, std::size_t count,
                                                   const std::string& gt_name);

}  // namespace ksmc::scene::bop
