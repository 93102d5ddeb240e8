#pragma once
// A small stereo or RGB-D scene for the imaging tests: 640 x 480, f = 525 px, a table seen from
// 0.75 m at 35 degrees below the horizon, two boxes standing on it.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "scene/imaging/object_db.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene::testing {

inline Camera test_camera(const std::string& id) {
  Camera c;
  c.id = id;
  c.width = 640;
  c.height = 480;
  c.K << 525, 0, 319.5, 0, 525, 239.5, 0, 0, 1;
  return c;
}

inline Scene imaging_scene(bool rgbd) {
  Scene s;
  s.version = 2;
  s.camera = test_camera(rgbd ? "rgbd" : "left");
  if (rgbd) {
    s.depth = DepthSensor{};
  } else {
    Camera right = test_camera("right");
    right.T_sensor_camera.translation() = Eigen::Vector3d(0.12, 0, 0);
    s.other_cameras.push_back(right);
  }
  // Table frame: z up; the camera looks along +y of the table, tilted down by 35 degrees.
  const double tilt = 35.0 * std::numbers::pi / 180.0;
  Eigen::Matrix3d R;  // columns: the table axes in the sensor frame
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, -std::cos(tilt), -std::sin(tilt));
  R.col(1) = R.col(2).cross(R.col(0));
  s.table.T_sensor_table.linear() = R;
  s.table.T_sensor_table.translation() = Eigen::Vector3d(0.06, 0.05, 0.75);
  s.table.half_extents = {0.5, 0.4, 0.02};
  auto add = [&](const std::string& id, const Eigen::Vector3d& half, double x, double y,
                 double yaw) {
    SceneObject o;
    o.id = id;
    o.constant = "O" + id;
    o.cls = "box";
    o.half_extents = half;
    o.pose_table.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    o.pose_table.translation() = Eigen::Vector3d(x, y, half.z());
    s.objects.push_back(o);
  };
  add("1", {0.06, 0.04, 0.08}, -0.05, 0.0, 0.5);
  add("2", {0.05, 0.05, 0.05}, 0.14, 0.05, -0.4);
  return s;
}

/// A database of the scene's boxes with procedural textures: object i's from seed seed_base + i.
inline ObjectDb procedural_db(const Scene& s, std::uint64_t seed_base) {
  ObjectDb db;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto& o = s.objects[i];
    db.objects.push_back(make_db_object(o.id, o.cls, o.half_extents,
                                        procedural_faces(o.half_extents, seed_base + i, 1000), {}));
  }
  return db;
}

}  // namespace ksmc::scene::testing
