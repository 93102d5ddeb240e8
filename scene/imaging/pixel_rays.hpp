#pragma once
/// Camera rays through pixels, the box face a ray meets first and the pixels a box covers: the
/// per-pixel geometry of the dense refinement (refine_dense.cpp), of hypothesis verification
/// (verify.cpp) and of the database's rendered views (db_views.cpp).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "scene/model/camera.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// The ray (camera frame, z = 1) through each pixel, undistorted when the camera has distortion.
[[nodiscard]] std::vector<Eigen::Vector3d> pixel_rays(const Camera& cam,
                                                      const std::vector<cv::Point2f>& px);

/// The first face (0..5, box_faces.hpp) of a box of half extents h that a camera ray meets, or -1
/// when it misses; `t` is the distance along the ray (the camera z, the ray having z = 1).
/// `box_from_cam` maps camera points into the box frame.
[[nodiscard]] int first_face(const Pose& box_from_cam, const Eigen::Vector3d& h,
                             const Eigen::Vector3d& ray, double& t);

/// The pixel rectangle spanned by the 8 corners of a box of half extents h projected into `cam`
/// (project_camera_point); nullopt when a corner is not in front of the camera.
[[nodiscard]] std::optional<Eigen::AlignedBox2d> box_pixel_bounds(const Camera& cam,
                                                                  const Pose& cam_from_box,
                                                                  const Eigen::Vector3d& h);

}  // namespace ksmc::scene
