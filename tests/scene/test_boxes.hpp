#pragma once
// Helpers for hand-built boxes in scene tests.

#include <Eigen/Geometry>
#include <random>

#include "scene/model/box.hpp"

namespace ksmc::scene::testing {

inline Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

inline Box box(Eigen::Vector3d centre, Eigen::Vector3d half,
               Eigen::Matrix3d axes = Eigen::Matrix3d::Identity()) {
  Box b;
  b.centre = centre;
  b.half_extents = half;
  b.axes = axes;
  return b;
}

/// A random rotation (uniform quaternion).
inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

/// A random box with half extents in [2 cm, 10 cm] and centre in a 30 cm cube.
inline Box random_box(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> h(0.02, 0.10), c(-0.15, 0.15);
  return box({c(rng), c(rng), c(rng)}, {h(rng), h(rng), h(rng)}, random_rotation(rng));
}

}  // namespace ksmc::scene::testing
