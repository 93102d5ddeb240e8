#include "scene/analysis/pnp.hpp"

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

namespace ksmc::scene {

std::optional<Pose> pnp_pose(const Scene& scene, std::size_t i, const Pose& guess_table) {
  const SceneObject& o = scene.objects.at(i);
  const std::size_t n = std::min(o.keypoints.model.size(), o.keypoints.image.size());
  if (n < 4) return std::nullopt;
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  object_points.reserve(n);
  image_points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& m = o.keypoints.model[k];
    const auto& p = o.keypoints.image[k];
    object_points.emplace_back(m.x(), m.y(), m.z());
    image_points.emplace_back(p.x(), p.y());
  }
  cv::Mat K;
  cv::eigen2cv(scene.camera.K, K);
  cv::Mat dist(1, static_cast<int>(scene.camera.dist.size()), CV_64F);
  for (std::size_t k = 0; k < scene.camera.dist.size(); ++k)
    dist.at<double>(0, static_cast<int>(k)) = scene.camera.dist[k];
  const Pose guess = scene.table.T_sensor_table * guess_table;
  cv::Mat R_guess;
  cv::eigen2cv(Eigen::Matrix3d(guess.linear()), R_guess);
  cv::Mat rvec, tvec(3, 1, CV_64F);
  cv::Rodrigues(R_guess, rvec);
  for (int k = 0; k < 3; ++k) tvec.at<double>(k) = guess.translation()(k);
  bool ok = false;
  try {
    ok = cv::solvePnP(object_points, image_points, K, dist.empty() ? cv::noArray() : dist, rvec,
                      tvec, /*useExtrinsicGuess=*/true, cv::SOLVEPNP_ITERATIVE);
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
  Pose sensor = Pose::Identity();
  sensor.linear() = Re;
  sensor.translation() = te;
  return scene.table.T_sensor_table.inverse() * sensor;
}

}  // namespace ksmc::scene
