#include "scene/analysis/pnp.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "scene/analysis/pose_delta.hpp"

namespace ksmc::scene {
namespace {

/// solvePnP (or solvePnPRansac) of object i in camera c; the pose in the table frame.
std::optional<Pose> camera_pnp(const Scene& scene, std::size_t i, std::size_t c,
                               const Pose& guess_table, bool ransac) {
  const SceneObject& o = scene.objects[i];
  const Camera& cam = scene.camera_at(c);
  const auto& pixels = o.keypoints.view(c);
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  for (std::size_t k = 0; k < std::min(o.keypoints.model.size(), pixels.size()); ++k) {
    if (!std::isfinite(pixels[k].x())) continue;
    const auto& m = o.keypoints.model[k];
    object_points.emplace_back(m.x(), m.y(), m.z());
    image_points.emplace_back(pixels[k].x(), pixels[k].y());
  }
  if (object_points.size() < 4) return std::nullopt;  // solvePnP asserts on fewer
  cv::Mat K;
  cv::eigen2cv(cam.K, K);
  cv::Mat dist(1, static_cast<int>(cam.dist.size()), CV_64F);
  for (std::size_t k = 0; k < cam.dist.size(); ++k)
    dist.at<double>(0, static_cast<int>(k)) = cam.dist[k];
  const Pose T_camera_table = cam.T_sensor_camera.inverse() * scene.table.T_sensor_table;
  const Pose guess = T_camera_table * guess_table;
  cv::Mat R_guess;
  cv::eigen2cv(Eigen::Matrix3d(guess.linear()), R_guess);
  cv::Mat rvec, tvec(3, 1, CV_64F);
  cv::Rodrigues(R_guess, rvec);
  for (int k = 0; k < 3; ++k) tvec.at<double>(k) = guess.translation()(k);
  bool ok = false;
  try {
    const cv::InputArray d = dist.empty() ? cv::noArray() : cv::InputArray(dist);
    if (ransac) {
      // Outliers of SIFT matching are tens of pixels off; inliers within 4 sigma.
      const double threshold = std::max(3.0, 4 * std::max(cam.sigma_x_px, cam.sigma_y_px));
      ok = cv::solvePnPRansac(object_points, image_points, K, d, rvec, tvec,
                              /*useExtrinsicGuess=*/true, 200, static_cast<float>(threshold), 0.99,
                              cv::noArray(), cv::SOLVEPNP_ITERATIVE);
    } else {
      ok = cv::solvePnP(object_points, image_points, K, d, rvec, tvec,
                        /*useExtrinsicGuess=*/true, cv::SOLVEPNP_ITERATIVE);
    }
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (!ok) return std::nullopt;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(tvec, te);
  if (!Re.allFinite() || !te.allFinite()) return std::nullopt;
  Pose camera = Pose::Identity();
  camera.linear() = Re;
  camera.translation() = te;
  return T_camera_table.inverse() * camera;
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
  const bool robust = lik.options().model == LikelihoodModel::Robust;
  Pose x = start;
  double lambda = 1e-3;
  for (int round = 0; round < (robust ? 4 : 1); ++round) {
    // Robust: iteratively reweighted least squares, the weights fixed within a round.
    const Eigen::VectorXd w = lik.inlier_weights(i, x);
    const Eigen::VectorXd* wp = robust ? &w : nullptr;
    Eigen::VectorXd r = lik.whitened_residuals(i, x, wp);
    if (r.size() < 6 || !r.allFinite()) return x;
    double cost = r.squaredNorm();
    for (int it = 0; it < 30; ++it) {
      Eigen::MatrixXd J(r.size(), 6);
      for (int a = 0; a < 6; ++a) {
        PoseDelta d = PoseDelta::Zero();
        const double h = a < 3 ? 1e-6 : 1e-7;
        d(a) = h;
        J.col(a) = (lik.whitened_residuals(i, apply_pose_delta(x, d), wp) - r) / h;
      }
      if (!J.allFinite()) return x;
      const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
      const PoseDelta g = J.transpose() * r;
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        Eigen::Matrix<double, 6, 6> A = JtJ;
        A.diagonal() *= 1 + lambda;
        const PoseDelta step = -A.ldlt().solve(g);
        if (!step.allFinite()) return x;
        const Pose next = apply_pose_delta(x, step);
        const Eigen::VectorXd rn = lik.whitened_residuals(i, next, wp);
        const double cn = rn.allFinite() ? rn.squaredNorm() : HUGE_VAL;
        if (cn < cost) {
          improved = true;
          const bool converged = cost - cn < 1e-12 * (1 + cost);
          x = next;
          r = rn;
          cost = cn;
          lambda = std::max(1e-9, lambda / 10);
          if (converged) it = 30;
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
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
      if (auto p = camera_pnp(scene, i, c, guess_table, robust)) starts.push_back(*p);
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
