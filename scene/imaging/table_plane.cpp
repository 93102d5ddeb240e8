#include <Eigen/SVD>
#include <algorithm>
#include <opencv2/core.hpp>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {

PlaneFit fit_table_plane(const std::vector<Eigen::Vector3d>& points, const DetectOptions& options) {
  PlaneFit fit;
  const int n = static_cast<int>(points.size());
  if (n < std::max(3, options.table_min_points)) return fit;
  cv::RNG rng(options.seed * 7919 + 3);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0;
  int best = 0;
  for (int it = 0; it < 500; ++it) {
    const Eigen::Vector3d& a = points[static_cast<std::size_t>(rng.uniform(0, n))];
    const Eigen::Vector3d& b = points[static_cast<std::size_t>(rng.uniform(0, n))];
    const Eigen::Vector3d& c = points[static_cast<std::size_t>(rng.uniform(0, n))];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-6) continue;
    normal.normalize();
    const double d = -normal.dot(a);
    int count = 0;
    for (const auto& p : points) count += std::abs(normal.dot(p) + d) <= options.table_inlier_m;
    if (count > best) {
      best = count;
      best_n = normal;
      best_d = d;
    }
  }
  if (best < options.table_min_points) return fit;
  // Least squares on the inliers: the centroid and the direction of least spread.
  std::vector<Eigen::Vector3d> inl;
  for (const auto& p : points)
    if (std::abs(best_n.dot(p) + best_d) <= options.table_inlier_m) inl.push_back(p);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : inl) centroid += p;
  centroid /= static_cast<double>(inl.size());
  Eigen::Matrix3Xd centred(3, static_cast<Eigen::Index>(inl.size()));
  for (std::size_t i = 0; i < inl.size(); ++i)
    centred.col(static_cast<Eigen::Index>(i)) = inl[i] - centroid;
  Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred, Eigen::ComputeThinU);
  Eigen::Vector3d z = svd.matrixU().col(2);
  if (z.dot(-centroid) < 0) z = -z;  // towards the camera (the sensor origin)
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  fit.T_sensor_table.linear().col(0) = x;
  fit.T_sensor_table.linear().col(1) = y;
  fit.T_sensor_table.linear().col(2) = z;
  fit.T_sensor_table.translation() = centroid;
  double hx = 0, hy = 0;
  const Pose table_from_sensor = fit.T_sensor_table.inverse();
  for (const auto& p : inl) {
    const Eigen::Vector3d q = table_from_sensor * p;
    hx = std::max(hx, std::abs(q.x()));
    hy = std::max(hy, std::abs(q.y()));
  }
  fit.half_extents = {hx + 0.02, hy + 0.02, 0.02};
  fit.inliers = static_cast<int>(inl.size());
  fit.found = true;
  return fit;
}

}  // namespace ksmc::scene
