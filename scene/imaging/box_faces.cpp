#include "scene/imaging/box_faces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ksmc::scene {

const char* box_face_name(int face) {
  static constexpr std::array<const char*, kBoxFaces> kNames{"+x", "-x", "+y", "-y", "+z", "-z"};
  return face >= 0 && face < kBoxFaces ? kNames[face] : "?";
}

int box_face_index(const std::string& name) {
  for (int f = 0; f < kBoxFaces; ++f)
    if (name == box_face_name(f)) return f;
  return -1;
}

FaceFrame box_face(const Eigen::Vector3d& half_extents, int face) {
  const int a = face / 2, b = (a + 1) % 3, c = (a + 2) % 3;
  const double s = face % 2 == 0 ? 1.0 : -1.0;
  FaceFrame f;
  f.normal = s * Eigen::Vector3d::Unit(a);
  f.centre = half_extents[a] * f.normal;
  f.u_dir = s * Eigen::Vector3d::Unit(b);
  f.v_dir = -Eigen::Vector3d::Unit(c);
  f.half_u = half_extents[b];
  f.half_v = half_extents[c];
  return f;
}

Eigen::Vector3d face_point(const FaceFrame& f, double x, double y, int width, int height) {
  const double nu = 2.0 * (x + 0.5) / width - 1.0, nv = 2.0 * (y + 0.5) / height - 1.0;
  return f.centre + nu * f.half_u * f.u_dir + nv * f.half_v * f.v_dir;
}

std::array<int, 2> face_texture_size(const FaceFrame& f, double px_per_m) {
  return {std::max(8, static_cast<int>(std::lround(2 * f.half_u * px_per_m))),
          std::max(8, static_cast<int>(std::lround(2 * f.half_v * px_per_m)))};
}

bool ray_box_entry(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
                   double& t, int& face) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > h[a]) return false;
      continue;
    }
    double t1 = (-h[a] - o[a]) / d[a], t2 = (h[a] - o[a]) / d[a];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = a;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return false;
  }
  if (axis < 0 || t_near <= 1e-9) return false;  // inside the box, or behind the ray's start
  t = t_near;
  face = 2 * axis + (d[axis] < 0 ? 0 : 1);  // moving towards -axis enters the + face
  return true;
}

}  // namespace ksmc::scene
