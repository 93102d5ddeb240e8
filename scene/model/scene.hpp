#pragma once
/// A table-top scene (../shared/SCENE_FORMAT.md): camera, table frame, objects as oriented boxes.
/// Everything geometric is in metres and in the table frame (z up, table surface z = 0) unless
/// the name says `sensor`.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace ksmc::scene {

using Pose = Eigen::Isometry3d;  ///< rigid transform object -> frame

struct Camera {
  int width = 640;
  int height = 480;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> dist;                   ///< OpenCV distortion coefficients (may be empty)
  double sigma_x_px = 1.0, sigma_y_px = 1.0;  ///< keypoint noise (paper: 1 px)
  std::string image;  ///< optional image file for overlays (relative to scene)
};

struct ProposalSigma {
  double rot_rad = 0.02;   ///< std. dev. of the rotation noise (axis-angle magnitude per axis)
  double trans_m = 0.005;  ///< std. dev. of the translation noise per axis
};

struct Keypoints {
  std::vector<Eigen::Vector3d> model;  ///< in the object (box) frame
  std::vector<Eigen::Vector2d> image;  ///< matched pixel positions, same length
};

struct SceneObject {
  std::string id;        ///< as in the file
  std::string constant;  ///< MLN constant (id mapped to a valid constant, see SCENE_FORMAT.md)
  std::string cls;       ///< "class"
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  Pose pose_table = Pose::Identity();  ///< box centre frame in the table frame
  ProposalSigma proposal;
  Keypoints keypoints;
};

struct Table {
  std::string id = "T";
  std::string constant = "T";
  Pose T_sensor_table = Pose::Identity();        ///< maps table-frame points into the sensor frame
  Eigen::Vector3d half_extents{0.6, 0.4, 0.02};  ///< the table box lies below z = 0
};

struct GroundTruth {
  std::vector<std::string> false_ids;
  std::vector<std::string> hidden_ids;
  std::vector<std::pair<std::string, std::string>> support;  ///< (supporter, supported)
};

struct Scene {
  std::string path;  ///< where it was read from (for relative image paths); may be empty
  Camera camera;
  bool has_camera = true;  ///< false when the file had no `camera` (evidence-only scenes)
  Table table;
  std::vector<SceneObject> objects;
  std::optional<GroundTruth> ground_truth;
  std::string provenance_json;  ///< the "provenance" member as JSON text, kept for outputs

  /// The table as a box pose in the table frame: centre at z = -half_extents.z().
  [[nodiscard]] Pose table_box_pose() const {
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(0, 0, -table.half_extents.z());
    return p;
  }
};

}  // namespace ksmc::scene
