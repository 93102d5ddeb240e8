#include "scene/model/box.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ksmc::scene {

Box Box::from_pose(const Pose& pose, const Eigen::Vector3d& half_extents) {
  Box b;
  b.centre = pose.translation();
  b.axes = pose.linear();
  b.half_extents = half_extents;
  return b;
}

std::array<Eigen::Vector3d, 8> Box::vertices() const {
  std::array<Eigen::Vector3d, 8> v;
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    v[static_cast<std::size_t>(i)] = centre + axes * s.cwiseProduct(half_extents);
  }
  return v;
}

double Box::min_z() const {
  // Half height of the box along z: sum over axes of |axis_i.z| * h_i.
  return centre.z() - axes.row(2).cwiseAbs().dot(half_extents);
}

double Box::max_z() const { return centre.z() + axes.row(2).cwiseAbs().dot(half_extents); }

SatResult sat_box_box(const Box& a, const Box& b) {
  const Eigen::Vector3d d = b.centre - a.centre;
  SatResult best;
  best.separation = -std::numeric_limits<double>::infinity();
  // Projected half-width of a box onto unit axis n.
  auto radius = [](const Box& box, const Eigen::Vector3d& n) {
    return (box.axes.transpose() * n).cwiseAbs().dot(box.half_extents);
  };
  auto test = [&](const Eigen::Vector3d& n, int index) {
    const double dist = d.dot(n);
    const double gap = std::abs(dist) - radius(a, n) - radius(b, n);
    if (gap > best.separation) {
      best.separation = gap;
      best.axis = dist >= 0 ? n : Eigen::Vector3d(-n);
      best.axis_index = index;
    }
  };
  for (int i = 0; i < 3; ++i) test(a.axes.col(i), i);
  for (int j = 0; j < 3; ++j) test(b.axes.col(j), 3 + j);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d n = a.axes.col(i).cross(b.axes.col(j));
      const double len = n.norm();
      if (len < 1e-9) continue;  // parallel edges: covered by the face axes
      test(n / len, 6 + 3 * i + j);
    }
  }
  return best;
}

double point_box_distance(const Box& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = box.axes.transpose() * (p - box.centre);
  const Eigen::Vector3d outside = (local.cwiseAbs() - box.half_extents).cwiseMax(0.0);
  return outside.norm();
}

bool box_contains(const Box& outer, const Box& inner, double slack) {
  for (const auto& v : inner.vertices()) {
    const Eigen::Vector3d local = outer.axes.transpose() * (v - outer.centre);
    if ((local.cwiseAbs() - outer.half_extents).maxCoeff() > slack) return false;
  }
  return true;
}

}  // namespace ksmc::scene
