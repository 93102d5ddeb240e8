#pragma once
/// Small pose perturbations shared by the chain's moves and the pose fits: a 6-vector
/// x = (rotation vector omega, translation d) moves a pose by R' = exp(omega) R (table frame,
/// about the box centre) and t' = t + d.

#include <Eigen/Geometry>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

using PoseDelta = Eigen::Matrix<double, 6, 1>;

[[nodiscard]] inline Pose apply_pose_delta(const Pose& pose, const PoseDelta& x) {
  Pose out = pose;
  const Eigen::Vector3d omega = x.head<3>();
  const double angle = omega.norm();
  if (angle > 0)
    out.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() * pose.linear();
  out.translation() += x.tail<3>();
  return out;
}

/// The delta that apply_pose_delta needs to move `from` to `to` (the rotation vector of
/// R_to R_from^T and the translation difference).
[[nodiscard]] inline PoseDelta pose_delta_between(const Pose& from, const Pose& to) {
  const Eigen::AngleAxisd aa(to.linear() * from.linear().transpose());
  PoseDelta x;
  x.head<3>() = aa.angle() * aa.axis();
  x.tail<3>() = to.translation() - from.translation();
  return x;
}

}  // namespace ksmc::scene
