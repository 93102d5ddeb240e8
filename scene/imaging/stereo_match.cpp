#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "scene/imaging/detect.hpp"
#include "scene/model/camera.hpp"

namespace ksmc::scene {
namespace {

cv::Mat to_cv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

/// Pixels without lens distortion (identity when the camera has none).
std::vector<cv::Point2f> undistorted(const Camera& cam, const std::vector<cv::Point2f>& px) {
  if (!has_distortion(cam) || px.empty()) return px;
  std::vector<cv::Point2f> out;
  const cv::Mat K = to_cv(cam.K);
  cv::undistortPoints(px, out, K, cv::Mat(cam.dist), cv::noArray(), K);
  return out;
}

std::vector<cv::Point2f> positions(const std::vector<cv::KeyPoint>& kps) {
  std::vector<cv::Point2f> out;
  cv::KeyPoint::convert(kps, out);
  return out;
}

/// Best match per query that passes the ratio test, else -1.
std::vector<int> best_matches(const cv::Mat& query, const cv::Mat& train, const cv::Mat& mask,
                              double ratio) {
  std::vector<int> best(static_cast<std::size_t>(query.rows), -1);
  if (query.empty() || train.empty()) return best;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(query, train, knn, 2, mask);
  for (const auto& m : knn) {
    if (m.empty()) continue;
    if (m.size() == 2 && m[0].distance > ratio * m[1].distance) continue;
    best[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
  }
  return best;
}

}  // namespace

std::vector<std::pair<int, int>> stereo_matches(const Scene& rig,
                                                const std::vector<cv::KeyPoint>& left,
                                                const cv::Mat& left_desc,
                                                const std::vector<cv::KeyPoint>& right,
                                                const cv::Mat& right_desc,
                                                const DetectOptions& options) {
  if (left_desc.empty() || right_desc.empty()) return {};
  const Camera& cl = rig.camera_at(0);
  const Camera& cr = rig.camera_at(1);
  const std::vector<cv::Point2f> pl = undistorted(cl, positions(left));
  const std::vector<cv::Point2f> pr = undistorted(cr, positions(right));
  // x_right = R x_left + t; F = K_r^-T [t]x R K_l^-1.
  const Pose right_from_left = cr.T_sensor_camera.inverse() * cl.T_sensor_camera;
  const Eigen::Matrix3d R = right_from_left.linear();
  const Eigen::Vector3d t = right_from_left.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d F = cr.K.inverse().transpose() * tx * R * cl.K.inverse();
  cv::Mat mask(static_cast<int>(pl.size()), static_cast<int>(pr.size()), CV_8U, cv::Scalar(0));
  for (std::size_t i = 0; i < pl.size(); ++i) {
    const Eigen::Vector3d line = F * Eigen::Vector3d(pl[i].x, pl[i].y, 1.0);
    const double norm = std::hypot(line.x(), line.y());
    if (norm < 1e-12) continue;
    auto* row = mask.ptr<unsigned char>(static_cast<int>(i));
    for (std::size_t j = 0; j < pr.size(); ++j) {
      const double dist = std::abs(line.x() * pr[j].x + line.y() * pr[j].y + line.z()) / norm;
      row[j] = dist <= options.epipolar_px ? 1 : 0;
    }
  }
  const std::vector<int> l2r = best_matches(left_desc, right_desc, mask, options.stereo_ratio);
  const std::vector<int> r2l = best_matches(right_desc, left_desc, mask.t(), options.stereo_ratio);
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < l2r.size(); ++i) {
    const int j = l2r[i];
    if (j >= 0 && r2l[static_cast<std::size_t>(j)] == static_cast<int>(i))
      out.emplace_back(static_cast<int>(i), j);
  }
  return out;
}

std::vector<Eigen::Vector3d> triangulate(const Scene& rig, const std::vector<cv::Point2f>& left,
                                         const std::vector<cv::Point2f>& right) {
  std::vector<Eigen::Vector3d> out;
  if (left.empty()) return out;
  const Camera& cl = rig.camera_at(0);
  const Camera& cr = rig.camera_at(1);
  auto projection = [](const Camera& cam) {
    const Pose cam_from_sensor = cam.T_sensor_camera.inverse();
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = cam_from_sensor.linear();
    P.col(3) = cam_from_sensor.translation();
    P = cam.K * P;
    cv::Mat m(3, 4, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m.at<double>(r, c) = P(r, c);
    return m;
  };
  const std::vector<cv::Point2f> ul = undistorted(cl, left), ur = undistorted(cr, right);
  cv::Mat l(2, static_cast<int>(ul.size()), CV_64F), r(2, static_cast<int>(ur.size()), CV_64F);
  for (std::size_t i = 0; i < ul.size(); ++i) {
    l.at<double>(0, static_cast<int>(i)) = ul[i].x;
    l.at<double>(1, static_cast<int>(i)) = ul[i].y;
    r.at<double>(0, static_cast<int>(i)) = ur[i].x;
    r.at<double>(1, static_cast<int>(i)) = ur[i].y;
  }
  cv::Mat X;
  cv::triangulatePoints(projection(cl), projection(cr), l, r, X);
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    out.emplace_back(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
  }
  return out;
}

}  // namespace ksmc::scene
