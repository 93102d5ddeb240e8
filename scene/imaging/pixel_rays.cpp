#include "scene/imaging/pixel_rays.hpp"

#include <opencv2/calib3d.hpp>

#include "scene/imaging/box_faces.hpp"

namespace ksmc::scene {

std::vector<Eigen::Vector3d> pixel_rays(const Camera& cam, const std::vector<cv::Point2f>& px) {
  std::vector<Eigen::Vector3d> rays(px.size());
  if (px.empty()) return rays;
  if (has_distortion(cam)) {
    cv::Mat K(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K(r, c);
    std::vector<cv::Point2f> n;
    cv::undistortPoints(px, n, K, cv::Mat(cam.dist));
    for (std::size_t k = 0; k < px.size(); ++k) rays[k] = Eigen::Vector3d(n[k].x, n[k].y, 1.0);
    return rays;
  }
  const Eigen::Matrix3d K_inv = cam.K.inverse();
  for (std::size_t k = 0; k < px.size(); ++k) {
    const Eigen::Vector3d r = K_inv * Eigen::Vector3d(px[k].x, px[k].y, 1.0);
    rays[k] = r / r.z();
  }
  return rays;
}

int first_face(const Pose& box_from_cam, const Eigen::Vector3d& h, const Eigen::Vector3d& ray,
               double& t) {
  int face = -1;
  if (!ray_box_entry(box_from_cam.translation(), box_from_cam.linear() * ray, h, t, face))
    return -1;
  return face;
}

std::optional<Eigen::AlignedBox2d> box_pixel_bounds(const Camera& cam, const Pose& cam_from_box,
                                                    const Eigen::Vector3d& h) {
  Eigen::AlignedBox2d bounds;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p =
        cam_from_box * Eigen::Vector3d((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(),
                                       (c & 4 ? 1 : -1) * h.z());
    if (p.z() <= 1e-6) return std::nullopt;
    bounds.extend(project_camera_point(cam, p));
  }
  return bounds;
}

}  // namespace ksmc::scene
