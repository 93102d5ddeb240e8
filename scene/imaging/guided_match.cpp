// Guided matching (docs/scene-detect.md "Pose estimation", step 6): once a pose of a database
// object is known, a 3D point of the image that the pose puts on a database point of the
// object needs no ratio test against the whole database, only a descriptor that agrees.
#include <limits>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {
namespace {

float distance_sq(const float* a, const float* b) {
  float s = 0;
  for (int i = 0; i < 128; ++i) {
    const float d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

}  // namespace

std::vector<int> guided_matches(const Pose& pose, const DbObject& object, int db_object,
                                const std::vector<Point3dCandidate>& candidates,
                                const cv::Mat& left_desc, const cv::Mat& right_desc, double tol,
                                const DetectOptions& options, std::vector<Correspondence>& all,
                                int* on_surface) {
  std::vector<int> out;
  int surface = 0;
  const Pose object_from_sensor = pose.inverse();
  const Eigen::Vector3d h = object.half_extents;
  const float factor_sq = static_cast<float>(options.guided_factor * options.guided_factor);
  const int n = object.num_keypoints();
  for (const Point3dCandidate& c : candidates) {
    const Eigen::Vector3d q = object_from_sensor * c.sensor;
    // On the box's surface (within tol): inside the grown box and outside the shrunk one.
    const Eigen::Vector3d a = q.cwiseAbs();
    if ((a - h).maxCoeff() > tol || (a - h).maxCoeff() < -tol) continue;
    ++surface;
    const float* dl = left_desc.ptr<float>(c.left);
    const float* dr = c.right >= 0 ? right_desc.ptr<float>(c.right) : nullptr;
    float best = std::numeric_limits<float>::max();
    int best_j = -1;
    for (int j = 0; j < n; ++j) {
      const float* p = object.points.ptr<float>(j);
      const double dx = p[0] - q.x(), dy = p[1] - q.y(), dz = p[2] - q.z();
      if (dx * dx + dy * dy + dz * dz > tol * tol) continue;
      const float* d = object.descriptors.ptr<float>(j);
      float s = distance_sq(dl, d);
      if (dr != nullptr) s = std::min(s, distance_sq(dr, d));
      if (s < best) {
        best = s;
        best_j = j;
      }
    }
    if (best_j < 0 || best > factor_sq * c.nearest_sq) continue;
    out.push_back(static_cast<int>(all.size()));
    all.push_back({db_object, best_j, c.sensor, c.left, c.right, c.depth_m, true});
  }
  if (on_surface != nullptr) *on_surface = surface;
  return out;
}

}  // namespace ksmc::scene
