#pragma once
/// Oriented boxes and the closed-form geometry the evidence needs: the separating-axis test over
/// the 15 candidate axes of two boxes (Gottschalk et al., "OBBTree", 1996), point-box distance,
/// containment and vertices. No FCL here (scene/evidence/fcl_box.hpp has the FCL queries).

#include <Eigen/Geometry>
#include <array>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// An oriented box: centre, rotation (columns = box axes in the frame) and half side lengths.
struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();

  /// A box with the given pose (box frame -> frame) and half extents.
  static Box from_pose(const Pose& pose, const Eigen::Vector3d& half_extents);
  /// The 8 corners.
  [[nodiscard]] std::array<Eigen::Vector3d, 8> vertices() const;
  /// Radius of the bounding sphere.
  [[nodiscard]] double radius() const { return half_extents.norm(); }
  /// Lowest and highest z of the box.
  [[nodiscard]] double min_z() const;
  [[nodiscard]] double max_z() const;
};

/// Result of the separating-axis test.
struct SatResult {
  /// Largest gap over the 15 axes when positive: a lower bound of the Euclidean distance (exact
  /// when the closest features are face-parallel). When <= 0 the boxes overlap or touch and
  /// -separation is the exact penetration depth (minimum translation distance): for convex
  /// polyhedra the minimum lies on a face normal or an edge-edge cross product.
  double separation = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis of `separation`, from a to b
  int axis_index = 0;  ///< 0-2 axes of a, 3-5 axes of b, 6-14 edge cross products a_i x b_j
};

/// Separating-axis test over the 15 axes. Edge cross products shorter than 1e-9 (parallel edges)
/// are skipped: the face axes already cover them.
SatResult sat_box_box(const Box& a, const Box& b);

/// Euclidean distance from a point to the box (0 inside).
double point_box_distance(const Box& box, const Eigen::Vector3d& p);
/// True when every vertex of `inner` lies in `outer` (within `slack` metres).
bool box_contains(const Box& outer, const Box& inner, double slack = 0.0);

}  // namespace ksmc::scene
