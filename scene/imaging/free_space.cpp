// Stereo free-space check (docs/scene-detect.md "Pose estimation", step 6): a box hypothesis is
// not there when the camera sees through it, i.e. when many of the 3D points whose viewing rays
// pass through the box lie well behind the box's front surface.
#include "scene/imaging/box_faces.hpp"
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
    double s_in = 0;  // where the ray from the eye through the point enters the box, metres
    int face = -1;
    if (!ray_box_entry(e, d / len, half_extents, s_in, face))
      continue;                           // misses, eye inside, box behind
    if (len < s_in - behind_m) continue;  // in front of it: an occluder says nothing
    ++valid;
    if (len > s_in + behind_m) ++through;
  }
  if (hits != nullptr) *hits = valid;
  return valid > 0 ? static_cast<double>(through) / valid : 0.0;
}

}  // namespace ksmc::scene
