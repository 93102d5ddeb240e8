#include "scene/analysis/pnp.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "scene/analysis/pose_delta.hpp"
#include "scene/analysis/pose_fit.hpp"
#include "scene/model/camera.hpp"

namespace ksmc::scene {
namespace {

/// The keypoints of object i that camera c sees.
struct CameraPoints {
  Eigen::Matrix3Xd model;
  Eigen::Matrix2Xd image;
};

CameraPoints camera_points(const Scene& scene, std::size_t i, std::size_t c) {
  const SceneObject& o = scene.objects[i];
  const auto& pixels = o.keypoints.view(c);
  std::vector<std::size_t> seen;
  for (std::size_t k = 0; k < std::min(o.keypoints.model.size(), pixels.size()); ++k)
    if (std::isfinite(pixels[k].x())) seen.push_back(k);
  CameraPoints pts{Eigen::Matrix3Xd(3, static_cast<Eigen::Index>(seen.size())),
                   Eigen::Matrix2Xd(2, static_cast<Eigen::Index>(seen.size()))};
  for (std::size_t j = 0; j < seen.size(); ++j) {
    pts.model.col(static_cast<Eigen::Index>(j)) = o.keypoints.model[seen[j]];
    pts.image.col(static_cast<Eigen::Index>(j)) = pixels[seen[j]];
  }
  return pts;
}

/// The reprojection fit of object i in camera c alone (the pose in the table frame), by
/// Levenberg-Marquardt from the guess; under the robust likelihood inside a RANSAC loop (the
/// paper's estimator) over 5-point samples, each fitted from the guess, with inliers within
/// max(3, 4 sigma) px and a fixed-seed generator, so the fit is reproducible.
std::optional<Pose> camera_fit(const Scene& scene, std::size_t i, std::size_t c,
                               const Pose& guess_table, bool ransac) {
  const CameraPoints pts = camera_points(scene, i, c);
  const Eigen::Index n = pts.model.cols();
  if (n < 4) return std::nullopt;
  const Camera& cam = scene.camera_at(c);
  const Pose T_camera_table = cam.T_sensor_camera.inverse() * scene.table.T_sensor_table;
  const Eigen::Array2d inv_sigma(1 / cam.sigma_x_px, 1 / cam.sigma_y_px);
  // Whitened residuals of the points in `cols` (every point when empty).
  auto residuals_of = [&](const std::vector<Eigen::Index>& cols) {
    // The points once per fit, not per evaluation.
    CameraPoints sub = pts;
    if (!cols.empty()) {
      sub.model.resize(3, static_cast<Eigen::Index>(cols.size()));
      sub.image.resize(2, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t j = 0; j < cols.size(); ++j) {
        sub.model.col(static_cast<Eigen::Index>(j)) = pts.model.col(cols[j]);
        sub.image.col(static_cast<Eigen::Index>(j)) = pts.image.col(cols[j]);
      }
    }
    return [&, sub = std::move(sub)](const Pose& pose_table) {
      const Eigen::Matrix2Xd px = project_points(cam, T_camera_table * pose_table, sub.model);
      Eigen::Matrix2Xd r = ((px - sub.image).array().colwise() * inv_sigma).matrix();
      return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.data(), r.size()));
    };
  };
  double lambda = 1e-3;
  if (!ransac) {
    const Pose p = fit_pose(residuals_of({}), guess_table, lambda);
    return p.matrix().allFinite() ? std::optional<Pose>(p) : std::nullopt;
  }
  const double threshold = std::max(3.0, 4 * std::max(cam.sigma_x_px, cam.sigma_y_px));
  auto inliers_of = [&](const Pose& pose_table) {
    const Eigen::Matrix2Xd px = project_points(cam, T_camera_table * pose_table, pts.model);
    std::vector<Eigen::Index> in;
    for (Eigen::Index k = 0; k < n; ++k)
      if ((px.col(k) - pts.image.col(k)).norm() < threshold) in.push_back(k);
    return in;
  };
  constexpr std::size_t kSample = 5;
  std::mt19937_64 rng(0x9e3779b9 + 131 * i + c);
  std::vector<Eigen::Index> best;
  const auto sample_size = std::min<std::size_t>(kSample, static_cast<std::size_t>(n));
  // Trials until a 5-point sample of inliers has been drawn with 99 % probability at the best
  // inlier fraction so far, at most 200 (OpenCV's solvePnPRansac default).
  for (int trial = 0, needed = 200; trial < needed; ++trial) {
    std::vector<Eigen::Index> sample;
    while (sample.size() < sample_size) {
      const auto k = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(n));
      if (std::find(sample.begin(), sample.end(), k) == sample.end()) sample.push_back(k);
    }
    double lam = 1e-3;
    std::vector<Eigen::Index> in = inliers_of(fit_pose(residuals_of(sample), guess_table, lam));
    if (in.size() <= best.size()) continue;
    best = std::move(in);
    const double w = static_cast<double>(best.size()) / static_cast<double>(n);
    const double miss = 1 - std::pow(w, static_cast<double>(sample_size));
    if (miss <= 1e-12) break;
    needed = std::min(needed, static_cast<int>(std::ceil(std::log(0.01) / std::log(miss))));
  }
  if (best.size() < 4) return std::nullopt;
  const Pose p = fit_pose(residuals_of(best), guess_table, lambda);
  return p.matrix().allFinite() ? std::optional<Pose>(p) : std::nullopt;
}

/// Kabsch/Umeyama fit of the model points to their RGB-D points (back-projected with the depth
/// camera's intrinsics, distortion ignored), in the table frame; RANSAC over 3-point samples when
/// `ransac` (inliers within 1 cm, a fixed-seed generator, so the fit is reproducible).
std::optional<Pose> depth_fit(const Scene& scene, std::size_t i, bool ransac) {
  if (!scene.depth) return std::nullopt;
  const SceneObject& o = scene.objects[i];
  const std::size_t c = scene.depth->camera;
  const Camera& cam = scene.camera_at(c);
  const auto& pixels = o.keypoints.view(c);
  const Pose T_table_camera =
      (cam.T_sensor_camera.inverse() * scene.table.T_sensor_table).inverse();
  const Eigen::Matrix3d K_inv = cam.K.inverse();
  std::vector<Eigen::Vector3d> src, dst;
  for (std::size_t k = 0; k < o.keypoints.depth_m.size() && k < pixels.size(); ++k) {
    const double z = o.keypoints.depth_m[k];
    if (!std::isfinite(z) || !std::isfinite(pixels[k].x())) continue;
    const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(pixels[k].x(), pixels[k].y(), 1.0);
    src.push_back(o.keypoints.model[k]);
    dst.push_back(T_table_camera * (z * ray / ray.z()));
  }
  if (src.size() < 3) return std::nullopt;
  auto fit = [&](const std::vector<std::size_t>& idx) -> std::optional<Pose> {
    Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(idx.size())), b(3, a.cols());
    for (std::size_t j = 0; j < idx.size(); ++j) {
      a.col(static_cast<Eigen::Index>(j)) = src[idx[j]];
      b.col(static_cast<Eigen::Index>(j)) = dst[idx[j]];
    }
    const Eigen::Matrix4d T = Eigen::umeyama(a, b, /*with_scaling=*/false);
    if (!T.allFinite()) return std::nullopt;
    Pose p = Pose::Identity();
    p.linear() = T.topLeftCorner<3, 3>();
    p.translation() = T.topRightCorner<3, 1>();
    return p;
  };
  std::vector<std::size_t> all(src.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  if (!ransac) return fit(all);
  constexpr double kInlierM = 0.01;
  std::mt19937_64 rng(0x5eed + i);
  std::vector<std::size_t> best_inliers;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<std::size_t> sample;
    while (sample.size() < 3) {
      const std::size_t k = rng() % src.size();
      if (std::find(sample.begin(), sample.end(), k) == sample.end()) sample.push_back(k);
    }
    const auto p = fit(sample);
    if (!p) continue;
    std::vector<std::size_t> inliers;
    for (std::size_t k = 0; k < src.size(); ++k)
      if ((*p * src[k] - dst[k]).norm() < kInlierM) inliers.push_back(k);
    if (inliers.size() > best_inliers.size()) best_inliers = std::move(inliers);
  }
  if (best_inliers.size() < 3) return std::nullopt;
  return fit(best_inliers);
}

}  // namespace

Pose refine_pose(const Likelihood& lik, std::size_t i, const Pose& start) {
  // Robust keypoints or a heavy-tailed pose term: iteratively reweighted.
  const bool robust =
      lik.options().model == LikelihoodModel::Robust || lik.options().pose_prior_broad_fraction > 0;
  Pose x = start;
  double lambda = 1e-3;
  for (int round = 0; round < (robust ? 4 : 1); ++round) {
    // Robust: iteratively reweighted least squares, the weights fixed within a round.
    const Eigen::VectorXd w = lik.inlier_weights(i, x);
    const Eigen::VectorXd* wp = robust ? &w : nullptr;
    const Eigen::VectorXd r = lik.whitened_residuals(i, x, wp);
    if (r.size() < 6 || !r.allFinite()) return x;
    x = fit_pose([&](const Pose& p) { return lik.whitened_residuals(i, p, wp); }, x, lambda);
  }
  return x;
}

std::optional<Pose> pnp_pose(const Scene& scene, const Likelihood& likelihood, std::size_t i,
                             const Pose& guess_table) {
  if (i >= scene.objects.size() || !likelihood.uses_keypoints(i)) return std::nullopt;
  const bool robust = likelihood.options().model == LikelihoodModel::Robust;
  std::vector<Pose> starts;
  for (std::size_t c = 0; c < scene.num_cameras(); ++c)
    if (c == 0 || c - 1 < scene.objects[i].keypoints.other_views.size())
      if (auto p = camera_fit(scene, i, c, guess_table, robust)) starts.push_back(*p);
  if (auto p = depth_fit(scene, i, robust)) starts.push_back(*p);
  if (starts.empty() && scene.num_cameras() <= 1 && !scene.depth) return std::nullopt;
  starts.push_back(guess_table);
  std::optional<Pose> best;
  double best_ll = -HUGE_VAL;
  for (const Pose& s : starts) {
    const Pose p = refine_pose(likelihood, i, s);
    const double ll = likelihood.object_log_likelihood(i, p);
    if (std::isfinite(ll) && ll > best_ll) best = p, best_ll = ll;
  }
  return best;
}

}  // namespace ksmc::scene
