#pragma once
/// A table-top scene (../shared/SCENE_FORMAT.md): camera, table frame, objects as oriented boxes.
/// Everything geometric is in metres and in the table frame (z up, table surface z = 0) unless
/// the name says `sensor`.

#include <Eigen/Geometry>
#include <cmath>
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
  /// Version 2: the camera's id in `cameras` (empty for a version-1 `camera`).
  std::string id;
  /// Version 2: maps the camera's points into the sensor frame (the frame of cameras[0], for
  /// which it is the identity). A stereo rig with baseline b along +x has t = [b, 0, 0].
  Pose T_sensor_camera = Pose::Identity();
};

/// Version 2, RGB-D: measured depths along the optical axis of one camera; the standard
/// deviation of a measurement at depth z is c0 + c2 z^2 metres (Kinect class: c2 about 1.4e-3).
struct DepthSensor {
  std::size_t camera = 0;  ///< index into Scene::cameras()
  double c0 = 0.0005;
  double c2 = 0.0014;
  [[nodiscard]] double sigma_m(double z) const { return c0 + c2 * z * z; }
};

struct ProposalSigma {
  double rot_rad = 0.02;   ///< std. dev. of the rotation noise (axis-angle magnitude per axis)
  double trans_m = 0.005;  ///< std. dev. of the translation noise per axis
};

struct Keypoints {
  std::vector<Eigen::Vector3d> model;  ///< in the object (box) frame
  /// Matched pixel positions in camera 0, same length as `model`; NaN where camera 0 does not see
  /// the point (version 2 `views` with null).
  std::vector<Eigen::Vector2d> image;
  /// Version 2: the views of cameras 1.. (views[c - 1] for camera c), each the length of `model`,
  /// NaN where unseen. Empty for a single camera.
  std::vector<std::vector<Eigen::Vector2d>> other_views;
  /// Version 2, RGB-D: measured depth of each model point (length of `model`, NaN where none),
  /// or empty.
  std::vector<double> depth_m;

  /// Pixels of the model points in camera c (0 = `image`).
  /// The keypoints in camera c; empty for a camera the object has no view of (an object
  /// without keypoints has no other_views at all).
  [[nodiscard]] const std::vector<Eigen::Vector2d>& view(std::size_t c) const {
    static const std::vector<Eigen::Vector2d> kNone;
    if (c == 0) return image;
    return c - 1 < other_views.size() ? other_views[c - 1] : kNone;
  }
  /// Number of observations: seen keypoints over all cameras plus measured depths.
  [[nodiscard]] std::size_t num_observations() const {
    std::size_t n = 0;
    for (std::size_t c = 0; c <= other_views.size(); ++c)
      for (const auto& p : view(c)) n += std::isfinite(p.x()) ? 1 : 0;
    for (double d : depth_m) n += std::isfinite(d) ? 1 : 0;
    return n;
  }
};

/// Another pose the estimator found for an object (version 2 `hypotheses`).
struct PoseHypothesis {
  Pose pose_table = Pose::Identity();
  std::optional<double> score;  ///< in [0, 1]
};

struct SceneObject {
  std::string id;        ///< as in the file
  std::string constant;  ///< MLN constant (id mapped to a valid constant, see SCENE_FORMAT.md)
  std::string cls;       ///< "class"
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  Pose pose_table = Pose::Identity();  ///< box centre frame in the table frame
  ProposalSigma proposal;
  Keypoints keypoints;
  std::optional<double> score;             ///< version 2: the estimator's confidence in [0, 1]
  std::vector<PoseHypothesis> hypotheses;  ///< version 2: other poses, `pose` ranks first
  std::string extra_json;                  ///< version 2 `extra`, kept as JSON text (never read)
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
  /// Version 2: false when the file had no `support` member ("support not labelled").
  bool support_labelled = true;
  /// Version 2: members other than false, hidden and support, kept as JSON text; ignored (with a
  /// warning) outside `scene eval`.
  std::vector<std::pair<std::string, std::string>> other_members;
};

struct Scene {
  std::string path;        ///< where it was read from (for relative image paths); may be empty
  Camera camera;           ///< camera 0 (version 2: cameras[0]), whose frame is the sensor frame
  bool has_camera = true;  ///< false when the file had no `camera` (evidence-only scenes)
  /// Version 2: cameras[1..] of the rig, each with its T_sensor_camera.
  std::vector<Camera> other_cameras;
  std::optional<DepthSensor> depth;  ///< version 2 RGB-D
  /// 2 when the file used a version-2 member (`cameras`, `depth`, `views`, ...): written back as
  /// version 2; else 1.
  int version = 1;
  std::string extra_json;  ///< version 2 top-level `extra`, kept as JSON text (never read)
  /// Warnings found while reading (no objects, no observations, ignored ground_truth members):
  /// for the commands to print.
  std::vector<std::string> warnings;
  Table table;
  std::vector<SceneObject> objects;
  std::optional<GroundTruth> ground_truth;
  std::string provenance_json;  ///< the "provenance" member as JSON text, kept for outputs

  [[nodiscard]] std::size_t num_cameras() const {
    return has_camera ? 1 + other_cameras.size() : 0;
  }
  /// Camera c of the rig (0 = `camera`).
  [[nodiscard]] const Camera& camera_at(std::size_t c) const {
    return c == 0 ? camera : other_cameras[c - 1];
  }

  /// The table as a box pose in the table frame: centre at z = -half_extents.z().
  [[nodiscard]] Pose table_box_pose() const {
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(0, 0, -table.half_extents.z());
    return p;
  }
};

}  // namespace ksmc::scene
