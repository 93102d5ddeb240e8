#include "scene/analysis/ray_snap.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "scene/analysis/numeric.hpp"

namespace ksmc::scene {

using detail::kInf;
using detail::log_add;

namespace {

double log_normal(double x, double mean, double sigma) {
  const double z = (x - mean) / sigma;
  return -0.5 * z * z - std::log(sigma * std::sqrt(2 * std::numbers::pi));
}

/// Half the vertical extent of a box with rotation R: its centre's height over its lowest point.
double half_height(const Eigen::Matrix3d& R, const Eigen::Vector3d& half) {
  return R.row(2).cwiseAbs().dot(half);
}

/// True when `point` (table frame) lies over the top face of box `pose` / `half`: within the
/// half extents along the box's two axes other than the one nearest the vertical.
bool over_footprint(const Pose& pose, const Eigen::Vector3d& half, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = pose.inverse() * point;
  int up = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(pose.linear()(2, k)) > std::abs(pose.linear()(2, up))) up = k;
  for (int k = 0; k < 3; ++k)
    if (k != up && std::abs(local(k)) > half(k)) return false;
  return true;
}

}  // namespace

RaySnaps::RaySnaps(const Scene& scene, std::span<const Pose> fits,
                   std::span<const Eigen::Matrix3d> fit_covariance, double snap_sigma_m,
                   double snap_weight)
    : snap_sigma_(snap_sigma_m) {
  objects_.resize(scene.objects.size());
  log_w_snap_ = std::log(snap_weight);
  log_w_fit_ = snap_weight < 1 ? std::log1p(-snap_weight) : -kInf;
  if (!scene.has_camera || scene.num_cameras() == 0) return;
  // The first camera's centre in the table frame.
  const Pose T_table_camera =
      scene.table.T_sensor_table.inverse() * scene.camera_at(0).T_sensor_camera;
  eye_ = T_table_camera.translation();
  for (std::size_t i = 0; i < scene.objects.size() && i < fits.size(); ++i) {
    ObjectSnap& o = objects_[i];
    o.half = scene.objects[i].half_extents;
    const Eigen::Vector3d ray = scene.objects[i].pose_table.translation() - eye_;
    if (ray.norm() < 1e-9 || i >= fit_covariance.size()) continue;
    o.v = ray.normalized();
    const double var = o.v.dot(fit_covariance[i] * o.v);
    if (!(var > 0) || !std::isfinite(var)) continue;
    o.fit_lambda = o.v.dot(fits[i].translation() - eye_);
    o.fit_sigma = std::sqrt(var);
  }
}

std::optional<double> RaySnaps::rest_lambda(std::span<const Pose> poses, std::size_t i) const {
  const ObjectSnap& o = objects_[i];
  // Moving away from the camera must go down, steeply enough for "resting" to mean something.
  if (o.fit_sigma <= 0 || o.v.z() > -0.2) return std::nullopt;
  const Pose& p = poses[i];
  const double lambda_now = o.v.dot(p.translation() - eye_);
  const Eigen::Vector3d base = p.translation() - lambda_now * o.v;  // the centre at lambda = 0
  const double r = half_height(p.linear(), o.half);
  const double reach = 5 * o.fit_sigma;
  // The lambda at which the box's lowest point is at height h.
  auto lambda_at = [&](double h) { return (h + r - base.z()) / o.v.z(); };
  std::optional<double> best;
  auto consider = [&](double lambda) {
    if (std::abs(lambda - o.fit_lambda) > reach) return;
    if (!best || lambda < *best) best = lambda;
  };
  consider(lambda_at(0.0));  // the table top
  for (std::size_t j = 0; j < poses.size(); ++j) {
    if (j == i) continue;
    const Eigen::Vector3d& hj = objects_[j].half;
    const double top = poses[j].translation().z() + half_height(poses[j].linear(), hj);
    if (top <= 0) continue;
    const double lambda = lambda_at(top);
    if (over_footprint(poses[j], hj, base + lambda * o.v)) consider(lambda);
  }
  return best;
}

double RaySnaps::log_density(std::size_t i, double lambda, double lambda_rest) const {
  const ObjectSnap& o = objects_[i];
  return log_add(log_w_snap_ + log_normal(lambda, lambda_rest, snap_sigma_),
                 log_w_fit_ + log_normal(lambda, o.fit_lambda, o.fit_sigma));
}

std::optional<RaySnapProposal> RaySnaps::propose(std::span<const Pose> poses, std::size_t i,
                                                 std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Both draws always, so the random stream does not depend on the scene.
  const double u = uniform(rng), z = n01(rng);
  const std::optional<double> rest = rest_lambda(poses, i);
  if (!rest) return std::nullopt;
  const ObjectSnap& o = objects_[i];
  const bool snap = std::log(u) < log_w_snap_;
  const double lambda = snap ? *rest + snap_sigma_ * z : o.fit_lambda + o.fit_sigma * z;
  const double lambda_now = o.v.dot(poses[i].translation() - eye_);
  RaySnapProposal out;
  out.pose = poses[i];
  out.pose.translation() += (lambda - lambda_now) * o.v;
  out.rest_lambda = *rest;
  out.log_q_ratio = log_density(i, lambda_now, *rest) - log_density(i, lambda, *rest);
  return out;
}

}  // namespace ksmc::scene
