// Stereo free-space check (docs/scene-detect.md "Pose estimation", step 6): a box hypothesis is
// not there when the camera sees through it, i.e. when many of the 3D points whose viewing rays
// pass through the box lie well behind the box's front surface.
#include <algorithm>
#include <limits>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {

double see_through_points(const Pose& sensor_from_object, const Eigen::Vector3d& half_extents,
                          const Eigen::Vector3d& eye, const std::vector<Eigen::Vector3d>& points,
                          double behind_m, int* hits) {
  const Pose object_from_sensor = sensor_from_object.inverse();
  const Eigen::Vector3d e = object_from_sensor * eye;
  int valid = 0, through = 0;
  for (const Eigen::Vector3d& x : points) {
    const Eigen::Vector3d p = object_from_sensor * x;
    const Eigen::Vector3d d = p - e;
    const double len = d.norm();
    if (!(len > 0)) continue;
    const Eigen::Vector3d u = d / len;
    // Slab test of the ray e + s u, s >= 0, against the box.
    double s_in = 0, s_out = std::numeric_limits<double>::max();
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      if (std::abs(u[a]) < 1e-12) {
        hit = std::abs(e[a]) <= half_extents[a];
        continue;
      }
      double s0 = (-half_extents[a] - e[a]) / u[a], s1 = (half_extents[a] - e[a]) / u[a];
      if (s0 > s1) std::swap(s0, s1);
      s_in = std::max(s_in, s0);
      s_out = std::min(s_out, s1);
      hit = s_in <= s_out;
    }
    if (!hit || s_in <= 0) continue;      // misses the box, or the eye is inside it
    if (len < s_in - behind_m) continue;  // in front of it: an occluder says nothing
    ++valid;
    if (len > s_in + behind_m) ++through;
  }
  if (hits != nullptr) *hits = valid;
  return valid > 0 ? static_cast<double>(through) / valid : 0.0;
}

}  // namespace ksmc::scene
