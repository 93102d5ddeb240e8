#include "scene/analysis/likelihood.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scene/model/camera.hpp"

namespace ksmc::scene {

std::string LikelihoodOptions::validate() const {
  if (!(pose_prior_rot_rad > 0) || !std::isfinite(pose_prior_rot_rad))
    return "pose_prior_rot_rad: must be a positive number";
  if (!(pose_prior_trans_m > 0) || !std::isfinite(pose_prior_trans_m))
    return "pose_prior_trans_m: must be a positive number";
  return {};
}

Likelihood::Likelihood(const Scene& scene, const LikelihoodOptions& options)
    : camera_(scene.camera), T_sensor_table_(scene.table.T_sensor_table), options_(options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  if (auto e = camera_projection_error(scene.camera); !e.empty()) throw std::invalid_argument(e);
  const double sx = scene.camera.sigma_x_px, sy = scene.camera.sigma_y_px;
  if (!(sx > 0) || !(sy > 0))
    throw std::invalid_argument("camera.keypoint_sigma_px: must be positive");
  inv_2sx2_ = 1.0 / (2 * sx * sx);
  inv_2sy2_ = 1.0 / (2 * sy * sy);
  log_norm_per_point_ = -std::log(2 * std::numbers::pi * sx * sy);
  const double sr = options.pose_prior_rot_rad, st = options.pose_prior_trans_m;
  log_norm_pose_ = -3 * std::log(sr * std::sqrt(2 * std::numbers::pi)) -
                   3 * std::log(st * std::sqrt(2 * std::numbers::pi));
  objects_.reserve(scene.objects.size());
  for (const auto& o : scene.objects) {
    if (!scene.has_camera && !o.keypoints.model.empty())
      throw std::invalid_argument("objects[id " + o.id +
                                  "].keypoints: the scene has no camera to project them with");
    ObjectTerm term;
    const auto n =
        static_cast<Eigen::Index>(std::min(o.keypoints.model.size(), o.keypoints.image.size()));
    term.model.resize(3, n);
    term.image.resize(2, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      term.model.col(k) = o.keypoints.model[k];
      term.image.col(k) = o.keypoints.image[k];
    }
    term.measured = o.pose_table;
    objects_.push_back(std::move(term));
  }
}

double Likelihood::object_log_likelihood(std::size_t i, const Pose& pose_table) const {
  const ObjectTerm& o = objects_[i];
  if (o.model.cols() == 0) {
    // Gaussian pose prior around the measured pose (see LikelihoodOptions).
    const Eigen::AngleAxisd err(o.measured.linear().transpose() * pose_table.linear());
    const double angle2 = err.angle() * err.angle();
    const double dt2 = (pose_table.translation() - o.measured.translation()).squaredNorm();
    const double sr = options_.pose_prior_rot_rad, st = options_.pose_prior_trans_m;
    return log_norm_pose_ - angle2 / (2 * sr * sr) - dt2 / (2 * st * st);
  }
  Eigen::Matrix2Xd pixels;
  project_points(camera_, T_sensor_table_ * pose_table, o.model, pixels);
  const Eigen::Matrix2Xd d = pixels - o.image;
  const double sum = inv_2sx2_ * d.row(0).squaredNorm() + inv_2sy2_ * d.row(1).squaredNorm();
  if (std::isnan(sum)) return -std::numeric_limits<double>::infinity();
  return static_cast<double>(o.model.cols()) * log_norm_per_point_ - sum;
}

double Likelihood::log_likelihood(std::span<const Pose> poses_table) const {
  if (poses_table.size() != objects_.size())
    throw std::invalid_argument("log_likelihood: one pose per object expected");
  double total = 0;
  for (std::size_t i = 0; i < objects_.size(); ++i)
    total += object_log_likelihood(i, poses_table[i]);
  return total;
}

double Likelihood::rms_reprojection_px(std::size_t i, const Pose& pose_table) const {
  const ObjectTerm& o = objects_[i];
  if (o.model.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix2Xd pixels;
  project_points(camera_, T_sensor_table_ * pose_table, o.model, pixels);
  return std::sqrt((pixels - o.image).squaredNorm() / static_cast<double>(o.model.cols()));
}

}  // namespace ksmc::scene
