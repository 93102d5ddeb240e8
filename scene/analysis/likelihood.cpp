#include "scene/analysis/likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "scene/analysis/numeric.hpp"
#include "scene/model/camera.hpp"

namespace ksmc::scene {

using detail::kInf;
using detail::log_add;

namespace {

/// The rotation vector (axis times angle, angle in [0, pi]) of a rotation matrix; smooth at the
/// identity (the finite-difference Jacobians of refine_pose go through it).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2 * q.vec();
  return 2 * std::atan2(s, q.w()) / s * q.vec();
}

/// The rotation part of the pose prior's exponent: -angle^2 / (2 sr^2).
double rotation_exponent(const Pose& anchor, const Pose& pose, double sr) {
  const double angle = rotation_vector(anchor.linear().transpose() * pose.linear()).norm();
  return -angle * angle / (2 * sr * sr);
}

}  // namespace

std::optional<PosePriorScope> parse_pose_prior_scope(const std::string& name) {
  if (name == "unobserved") return PosePriorScope::Unobserved;
  if (name == "all") return PosePriorScope::All;
  return std::nullopt;
}

const char* pose_prior_scope_name(PosePriorScope s) {
  return s == PosePriorScope::All ? "all" : "unobserved";
}

std::optional<LikelihoodModel> parse_likelihood_model(const std::string& name) {
  if (name == "gaussian") return LikelihoodModel::Gaussian;
  if (name == "robust") return LikelihoodModel::Robust;
  return std::nullopt;
}

const char* likelihood_model_name(LikelihoodModel m) {
  return m == LikelihoodModel::Robust ? "robust" : "gaussian";
}

std::string LikelihoodOptions::validate() const {
  if (!(pose_prior_rot_rad > 0) || !std::isfinite(pose_prior_rot_rad))
    return "pose_prior_rot_rad: must be a positive number";
  if (!(pose_prior_trans_m > 0) || !std::isfinite(pose_prior_trans_m))
    return "pose_prior_trans_m: must be a positive number";
  if (!(pose_prior_depth_m >= 0) || !std::isfinite(pose_prior_depth_m))
    return "pose_prior_depth_m: must be a number >= 0 (0: pose_prior_trans_m)";
  if (!(pose_prior_depth_dof >= 0) || !std::isfinite(pose_prior_depth_dof))
    return "pose_prior_depth_dof: must be a number >= 0 (0: Gaussian)";
  if (!(pose_prior_broad_fraction >= 0 && pose_prior_broad_fraction < 1))
    return "pose_prior_broad_fraction: must be in [0, 1)";
  if (!(pose_prior_broad_scale >= 1) || !std::isfinite(pose_prior_broad_scale))
    return "pose_prior_broad_scale: must be a finite number >= 1";
  if (!(outlier_fraction > 0 && outlier_fraction < 1)) return "outlier_fraction: must be in (0, 1)";
  if (!(depth_outlier_range_m > 0) || !std::isfinite(depth_outlier_range_m))
    return "depth_outlier_range_m: must be a positive number";
  return {};
}

Likelihood::Likelihood(const Scene& scene, const LikelihoodOptions& options)
    : options_(options), robust_(options.model == LikelihoodModel::Robust) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  const double F = options.outlier_fraction;
  log_inlier_ = robust_ ? std::log1p(-F) : 0.0;
  log_outlier_depth_ = std::log(F / options.depth_outlier_range_m);
  for (std::size_t c = 0; c < scene.num_cameras(); ++c) {
    const Camera& cam = scene.camera_at(c);
    if (auto e = camera_projection_error(cam); !e.empty()) throw std::invalid_argument(e);
    const double sx = cam.sigma_x_px, sy = cam.sigma_y_px;
    if (!(sx > 0) || !(sy > 0))
      throw std::invalid_argument("camera.keypoint_sigma_px: must be positive");
    CameraTerm t;
    t.camera = cam;
    t.T_camera_table = cam.T_sensor_camera.inverse() * scene.table.T_sensor_table;
    t.inv_2sx2 = 1.0 / (2 * sx * sx);
    t.inv_2sy2 = 1.0 / (2 * sy * sy);
    t.inv_sx = 1.0 / sx;
    t.inv_sy = 1.0 / sy;
    t.log_norm_per_point = -std::log(2 * std::numbers::pi * sx * sy);
    t.log_outlier = std::log(F / (static_cast<double>(cam.width) * cam.height));
    cameras_.push_back(std::move(t));
  }
  if (scene.depth) T_depth_table_ = cameras_.at(scene.depth->camera).T_camera_table;
  const double sr = options.pose_prior_rot_rad, st = options.pose_prior_trans_m;
  depth_sigma_m_ = options.pose_prior_depth_m > 0 ? options.pose_prior_depth_m : st;
  isotropic_pose_ = depth_sigma_m_ == st && options.pose_prior_depth_dof == 0;
  log_norm_pose_ = -3 * std::log(sr * std::sqrt(2 * std::numbers::pi)) -
                   2 * std::log(st * std::sqrt(2 * std::numbers::pi));
  if (isotropic_pose_) {
    // The earlier expression exactly, so that the default chains stay bit for bit.
    log_norm_pose_ = -3 * std::log(sr * std::sqrt(2 * std::numbers::pi)) -
                     3 * std::log(st * std::sqrt(2 * std::numbers::pi));
  } else if (const double nu = options.pose_prior_depth_dof; nu > 0) {
    // Student-t of scale s along the ray; s^2 = sigma^2 (nu + 1) / nu matches the Gaussian's
    // curvature at 0.
    depth_t_scale_m_ = depth_sigma_m_ * std::sqrt((nu + 1) / nu);
    log_norm_pose_ += std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2) -
                      0.5 * std::log(nu * std::numbers::pi) - std::log(depth_t_scale_m_);
  } else {
    log_norm_pose_ -= std::log(depth_sigma_m_ * std::sqrt(2 * std::numbers::pi));
  }
  // The first camera's centre in the table frame (the origin of every line of sight).
  const Eigen::Vector3d eye =
      scene.has_camera ? Eigen::Vector3d(cameras_.front().T_camera_table.inverse().translation())
                       : Eigen::Vector3d(0, 0, 1);
  if (options.pose_prior_broad_fraction > 0) {
    log_narrow_ = std::log1p(-options.pose_prior_broad_fraction);
    log_broad_ =
        std::log(options.pose_prior_broad_fraction) - 6 * std::log(options.pose_prior_broad_scale);
  }
  objects_.reserve(scene.objects.size());
  for (const auto& o : scene.objects) {
    if (!scene.has_camera && !o.keypoints.model.empty())
      throw std::invalid_argument("objects[id " + o.id +
                                  "].keypoints: the scene has no camera to project them with");
    ObjectTerm term;
    const std::size_t n = o.keypoints.model.size();
    for (std::size_t c = 0; c < scene.num_cameras() && n > 0; ++c) {
      if (c > 0 && c - 1 >= o.keypoints.other_views.size()) break;
      const auto& pixels = o.keypoints.view(c);
      View v;
      v.camera = c;
      std::vector<std::size_t> seen;
      for (std::size_t k = 0; k < std::min(n, pixels.size()); ++k)
        if (std::isfinite(pixels[k].x())) seen.push_back(k);
      if (seen.empty()) continue;
      v.model.resize(3, static_cast<Eigen::Index>(seen.size()));
      v.image.resize(2, static_cast<Eigen::Index>(seen.size()));
      for (std::size_t j = 0; j < seen.size(); ++j) {
        v.model.col(static_cast<Eigen::Index>(j)) = o.keypoints.model[seen[j]];
        v.image.col(static_cast<Eigen::Index>(j)) = pixels[seen[j]];
      }
      term.observations += seen.size();
      term.views.push_back(std::move(v));
    }
    if (scene.depth && !o.keypoints.depth_m.empty()) {
      std::vector<std::size_t> seen;
      for (std::size_t k = 0; k < std::min(n, o.keypoints.depth_m.size()); ++k)
        if (std::isfinite(o.keypoints.depth_m[k])) seen.push_back(k);
      const auto m = static_cast<Eigen::Index>(seen.size());
      term.depth.model.resize(3, m);
      term.depth.depth.resize(m);
      term.depth.inv_sigma.resize(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const double z = o.keypoints.depth_m[seen[static_cast<std::size_t>(j)]];
        const double sigma = scene.depth->sigma_m(z);
        term.depth.model.col(j) = o.keypoints.model[seen[static_cast<std::size_t>(j)]];
        term.depth.depth(j) = z;
        term.depth.inv_sigma(j) = 1.0 / sigma;
        term.depth.log_norm -= std::log(std::sqrt(2 * std::numbers::pi) * sigma);
      }
      term.observations += seen.size();
    }
    // The pose prior's mixture: weights proportional to the scores when every pose has one.
    bool all_scored = o.score.has_value();
    for (const auto& h : o.hypotheses) all_scored = all_scored && h.score.has_value();
    double total = 0;
    term.anchors.push_back({o.pose_table, all_scored ? *o.score : 1.0});
    for (const auto& h : o.hypotheses)
      term.anchors.push_back({h.pose_table, all_scored ? *h.score : 1.0});
    for (const auto& a : term.anchors) total += a.log_weight;
    for (auto& a : term.anchors) {
      a.log_weight = total > 0 ? std::log(a.log_weight / total)
                               : -std::log(static_cast<double>(term.anchors.size()));
      const Eigen::Vector3d ray = a.pose.translation() - eye;
      if (ray.norm() > 1e-9) a.line_of_sight = ray.normalized();
    }
    objects_.push_back(std::move(term));
  }
}

Eigen::Vector3d Likelihood::whitened_translation(const Anchor& anchor,
                                                 const Pose& pose_table) const {
  const Eigen::Vector3d d = pose_table.translation() - anchor.pose.translation();
  const double st = options_.pose_prior_trans_m;
  if (isotropic_pose_) return d / st;
  const Eigen::Vector3d& v = anchor.line_of_sight;
  const double along = v.dot(d);
  // Across the ray d / st; along it z with z^2 / 2 the term's cost: along / sigma (Gaussian), or
  // sign(x) sqrt((nu + 1) log(1 + x^2 / nu)) with x = along / s (Student-t).
  double z = along / depth_sigma_m_;
  if (const double nu = options_.pose_prior_depth_dof; nu > 0) {
    const double x = along / depth_t_scale_m_;
    z = std::copysign(std::sqrt((nu + 1) * std::log1p(x * x / nu)), x);
  }
  return (d - along * v) / st + z * v;
}

double Likelihood::anchor_term(const Anchor& anchor, const Pose& pose_table) const {
  const double sr = options_.pose_prior_rot_rad, st = options_.pose_prior_trans_m;
  const double e =
      isotropic_pose_
          ? rotation_exponent(anchor.pose, pose_table, sr) -
                (pose_table.translation() - anchor.pose.translation()).squaredNorm() / (2 * st * st)
          : rotation_exponent(anchor.pose, pose_table, sr) -
                0.5 * whitened_translation(anchor, pose_table).squaredNorm();
  if (options_.pose_prior_broad_fraction <= 0) return log_norm_pose_ + e;
  const double s = options_.pose_prior_broad_scale;
  return log_norm_pose_ + log_add(log_narrow_ + e, log_broad_ + e / (s * s));
}

double Likelihood::pose_prior(const ObjectTerm& o, const Pose& pose_table) const {
  double out = -kInf;
  for (const Anchor& a : o.anchors) out = log_add(out, a.log_weight + anchor_term(a, pose_table));
  return out;
}

const Likelihood::Anchor& Likelihood::nearest_anchor(const ObjectTerm& o,
                                                     const Pose& pose_table) const {
  const Anchor* best = &o.anchors.front();
  double best_v = -kInf;
  for (const Anchor& a : o.anchors) {
    const double v = a.log_weight + anchor_term(a, pose_table);
    if (v > best_v) best = &a, best_v = v;
  }
  return *best;
}

double Likelihood::view_term(const View& v, const Pose& pose_table) const {
  const CameraTerm& c = cameras_[v.camera];
  Eigen::Matrix2Xd pixels;
  project_points(c.camera, c.T_camera_table * pose_table, v.model, pixels);
  const Eigen::Matrix2Xd d = pixels - v.image;
  if (!robust_) {
    const double sum = c.inv_2sx2 * d.row(0).squaredNorm() + c.inv_2sy2 * d.row(1).squaredNorm();
    if (std::isnan(sum)) return -kInf;
    return static_cast<double>(v.model.cols()) * c.log_norm_per_point - sum;
  }
  double total = 0;
  const double in = log_inlier_ + c.log_norm_per_point;
  for (Eigen::Index k = 0; k < d.cols(); ++k) {
    const double q = c.inv_2sx2 * d(0, k) * d(0, k) + c.inv_2sy2 * d(1, k) * d(1, k);
    if (std::isnan(q)) return -kInf;
    total += log_add(in - q, c.log_outlier);
  }
  return total;
}

double Likelihood::depth_term(const DepthTerm& d, const Pose& pose_table) const {
  if (d.model.cols() == 0) return 0;
  const Pose T = T_depth_table_ * pose_table;
  const Eigen::VectorXd z = (T.linear().row(2) * d.model).transpose().array() + T.translation().z();
  const Eigen::ArrayXd r = (z - d.depth).array() * d.inv_sigma.array();
  if (!robust_) return d.log_norm - 0.5 * r.square().sum();
  double total = 0;
  const double norm = d.log_norm / static_cast<double>(d.model.cols());  // mean log normaliser
  for (Eigen::Index k = 0; k < r.size(); ++k)
    total += log_add(log_inlier_ + norm - 0.5 * r(k) * r(k), log_outlier_depth_);
  return total;
}

double Likelihood::object_log_likelihood(std::size_t i, const Pose& pose_table) const {
  const ObjectTerm& o = objects_[i];
  if (o.observations == 0) return pose_prior(o, pose_table);
  double total = depth_term(o.depth, pose_table);
  for (const View& v : o.views) total += view_term(v, pose_table);
  if (scores_pose(o)) total += pose_prior(o, pose_table);
  return total;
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
  double sq = 0;
  Eigen::Index n = 0;
  for (const View& v : o.views) {
    const CameraTerm& c = cameras_[v.camera];
    Eigen::Matrix2Xd pixels;
    project_points(c.camera, c.T_camera_table * pose_table, v.model, pixels);
    sq += (pixels - v.image).squaredNorm();
    n += v.model.cols();
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(sq / static_cast<double>(n));
}

Eigen::VectorXd Likelihood::whitened_residuals(std::size_t i, const Pose& pose_table,
                                               const Eigen::VectorXd* weights) const {
  const ObjectTerm& o = objects_[i];
  Eigen::Index size = o.depth.model.cols() + (scores_pose(o) ? 6 : 0);
  for (const View& v : o.views) size += 2 * v.model.cols();
  Eigen::VectorXd r(size);
  Eigen::Index at = 0;
  for (const View& v : o.views) {
    const CameraTerm& c = cameras_[v.camera];
    Eigen::Matrix2Xd pixels;
    project_points(c.camera, c.T_camera_table * pose_table, v.model, pixels);
    for (Eigen::Index k = 0; k < v.model.cols(); ++k) {
      r(at++) = (pixels(0, k) - v.image(0, k)) * c.inv_sx;
      r(at++) = (pixels(1, k) - v.image(1, k)) * c.inv_sy;
    }
  }
  if (o.depth.model.cols() > 0) {
    const Pose T = T_depth_table_ * pose_table;
    for (Eigen::Index k = 0; k < o.depth.model.cols(); ++k) {
      const double z = T.linear().row(2).dot(o.depth.model.col(k)) + T.translation().z();
      r(at++) = (z - o.depth.depth(k)) * o.depth.inv_sigma(k);
    }
  }
  if (scores_pose(o)) {
    const Anchor& a = nearest_anchor(o, pose_table);
    r.segment<3>(at) = rotation_vector(a.pose.linear().transpose() * pose_table.linear()) /
                       options_.pose_prior_rot_rad;
    r.segment<3>(at + 3) = whitened_translation(a, pose_table);
    at += 6;
  }
  r.conservativeResize(at);
  if (weights != nullptr) r.array() *= weights->array().sqrt();
  return r;
}

Eigen::VectorXd Likelihood::inlier_weights(std::size_t i, const Pose& pose_table) const {
  const Eigen::VectorXd r = whitened_residuals(i, pose_table);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(r.size());
  const ObjectTerm& o = objects_[i];
  if (scores_pose(o) && options_.pose_prior_broad_fraction > 0 && r.size() >= 6) {
    // The heavy-tailed pose term as reweighted least squares: the narrow component's
    // responsibility plus the broad one's over scale^2 (the last six residuals).
    const double q = 0.5 * r.tail<6>().squaredNorm(),
                 s2 = std::pow(options_.pose_prior_broad_scale, 2);
    const double narrow = log_narrow_ - q, broad = log_broad_ - q / s2;
    const double resp = std::exp(narrow - log_add(narrow, broad));
    w.tail<6>().setConstant(resp + (1 - resp) / s2);
  }
  if (!robust_) return w;
  Eigen::Index at = 0;
  for (const View& v : o.views) {
    const CameraTerm& c = cameras_[v.camera];
    for (Eigen::Index k = 0; k < v.model.cols(); ++k, at += 2) {
      const double in =
          log_inlier_ + c.log_norm_per_point - 0.5 * (r(at) * r(at) + r(at + 1) * r(at + 1));
      const double p = std::exp(in - log_add(in, c.log_outlier));
      w(at) = w(at + 1) = std::isfinite(p) ? p : 0.0;
    }
  }
  const double norm =
      o.depth.model.cols() > 0 ? o.depth.log_norm / static_cast<double>(o.depth.model.cols()) : 0;
  const Eigen::Index depth_end = at + o.depth.model.cols();  // the pose term's weights stay 1
  for (; at < depth_end; ++at) {
    const double in = log_inlier_ + norm - 0.5 * r(at) * r(at);
    const double p = std::exp(in - log_add(in, log_outlier_depth_));
    w(at) = std::isfinite(p) ? p : 0.0;
  }
  return w;
}

}  // namespace ksmc::scene
