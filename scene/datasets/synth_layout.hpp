#pragma once
/// Internal to the scene generator (scene/synth*.cpp): a random layout of boxes in the table
/// frame before it is checked against its labels.

#include <Eigen/Geometry>
#include <vector>

#include "scene/datasets/synth.hpp"

namespace ksmc::scene::detail {

struct LayoutBody {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  Pose pose = Pose::Identity();  ///< true pose, table frame
  SynthRole role = SynthRole::Base;
  /// Index of the body it rests or leans on (-1: the table); for a false estimate the body it
  /// penetrates (-1: the table).
  int rests_on = -1;
  bool removed = false;  ///< a hidden supporter: in the world, not in the observed set
  const char* cls = "box";
};

struct Layout {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();     ///< camera centre, table frame
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< point the camera looks at
  std::vector<LayoutBody> bodies;                    ///< real boxes, then false estimates
};

/// One random layout (labels by construction, not yet checked against the evidence).
Layout random_layout(const SynthOptions& options, SynthRng& rng);

/// T_sensor_table of a camera at `eye` looking at `target` (x right, y down, z forward; the
/// table's z axis points up in the image).
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace ksmc::scene::detail
