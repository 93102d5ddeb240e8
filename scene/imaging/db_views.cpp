#include "scene/imaging/db_views.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/pixel_rays.hpp"
#include "scene/imaging/render.hpp"

namespace ksmc::scene {
namespace {

/// The box's rotation into the table frame with box axis `up` (0 x, 1 y, 2 z) along table z.
Eigen::Matrix3d standing_on(int up) {
  if (up == 0) return Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).matrix();
  if (up == 1) return Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
  return Eigen::Matrix3d::Identity();
}

/// The camera (x right, y down, z forward) at `eye` looking at `target`, as T_table_camera.
Pose camera_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose T = Pose::Identity();
  T.linear() << x, z.cross(x), z;
  T.translation() = eye;
  return T;
}

/// A one-object scene seen by a camera cropped to the box's projection (principal point moved,
/// so the pixels are those of the full camera).
Scene view_scene(const DbObject& o, const Pose& box_pose, const Pose& table_from_camera,
                 const DbViewOptions& v) {
  Scene s;
  s.version = 2;
  s.table.half_extents = {1.5, 1.5, 0.02};
  s.table.T_sensor_table = table_from_camera.inverse();
  SceneObject obj;
  obj.id = obj.cls = o.name;
  obj.half_extents = o.half_extents;
  obj.pose_table = box_pose;
  s.objects.push_back(obj);
  Camera full;  // the view's camera before the crop, principal point at the origin
  full.K << v.focal_px, 0, 0, 0, v.focal_px, 0, 0, 0, 1;
  // The camera stays outside the box (distance_of), so every corner is in front of it.
  const Eigen::AlignedBox2d b =
      box_pixel_bounds(full, s.table.T_sensor_table * box_pose, o.half_extents).value();
  const double u0 = b.min().x(), v0 = b.min().y(), u1 = b.max().x(), v1 = b.max().y();
  const double x0 = std::floor(u0) - v.margin_px, y0 = std::floor(v0) - v.margin_px;
  s.camera.width = static_cast<int>(std::ceil(u1) - x0) + v.margin_px + 1;
  s.camera.height = static_cast<int>(std::ceil(v1) - y0) + v.margin_px + 1;
  s.camera.K << v.focal_px, 0, -x0, 0, v.focal_px, -y0, 0, 0, 1;
  s.camera.id = "view";
  return s;
}

/// The camera's distance from the box centre: as asked, but outside a box larger than it.
double distance_of(const DbObject& o, double asked) {
  return std::max(asked, 1.5 * o.half_extents.norm());
}

struct ViewKeypoint {
  Eigen::Vector3d p;  // box frame
  int face;
  cv::Mat descriptor;  // 1 x 128 CV_32F
};

/// What the renderer draws: the object's box and textures, without keypoints. The renderer
/// samples textures bilinearly, so a face image much finer than a view's sub-pixels (a
/// photograph of the face) is first reduced to about twice their resolution, else it aliases.
ObjectDb render_source(const DbObject& o, const DbViewOptions& views) {
  const double r_min = *std::min_element(views.distances_m.begin(), views.distances_m.end());
  const double near = std::max(0.05, distance_of(o, r_min) - o.half_extents.norm());
  const double max_px_per_m = 2.0 * RenderOptions{}.supersample * views.focal_px / near;
  ObjectDb db;
  db.objects.emplace_back();
  db.objects[0].name = o.name;
  db.objects[0].half_extents = o.half_extents;
  db.objects[0].textures = o.textures;
  for (int f = 0; f < kBoxFaces; ++f) {
    cv::Mat& tex = db.objects[0].textures[f];
    if (tex.empty()) continue;
    const FaceFrame frame = box_face(o.half_extents, f);
    const double px_per_m = std::max(tex.cols / (2 * frame.half_u), tex.rows / (2 * frame.half_v));
    if (px_per_m <= max_px_per_m) continue;
    cv::Mat reduced;
    cv::resize(tex, reduced, cv::Size(), max_px_per_m / px_per_m, max_px_per_m / px_per_m,
               cv::INTER_AREA);
    tex = reduced;
  }
  return db;
}

/// The keypoints of one rendered view that lie on a textured face of the box, the strongest
/// `max_keypoints` first.
std::vector<ViewKeypoint> view_keypoints(const DbObject& o, const ObjectDb& source,
                                         const Pose& box_pose, const Pose& table_from_camera,
                                         std::uint64_t seed, cv::SIFT& sift, int max_keypoints,
                                         const DbViewOptions& views) {
  const Scene s = view_scene(o, box_pose, table_from_camera, views);
  RenderOptions ro;
  ro.seed = seed;
  const cv::Mat colour = render_scene(s, source, ro).views[0].colour;
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> kps;
  cv::Mat d;
  sift.detectAndCompute(grey, cv::noArray(), kps, d);
  // Where each keypoint's ray enters the box (box frame).
  const Pose box_from_camera = box_pose.inverse() * table_from_camera;
  const Eigen::Matrix3d K_inv = s.camera.K.inverse();
  std::vector<int> on_box;
  std::vector<ViewKeypoint> found(kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const Eigen::Vector3d ray =
        box_from_camera.linear() * (K_inv * Eigen::Vector3d(kps[i].pt.x, kps[i].pt.y, 1.0));
    double t = 0;
    int face = -1;
    if (!ray_box_entry(box_from_camera.translation(), ray, o.half_extents, t, face) ||
        o.textures[face].empty())
      continue;
    found[i] = {box_from_camera.translation() + t * ray, face, d.row(static_cast<int>(i))};
    on_box.push_back(static_cast<int>(i));
  }
  std::stable_sort(on_box.begin(), on_box.end(),
                   [&](int a, int b) { return kps[a].response > kps[b].response; });
  if (static_cast<int>(on_box.size()) > max_keypoints)
    on_box.resize(static_cast<std::size_t>(max_keypoints));
  std::vector<ViewKeypoint> out;
  for (const int i : on_box) out.push_back(found[static_cast<std::size_t>(i)]);
  return out;
}

}  // namespace

void add_rendered_view_keypoints(DbObject& o, const ModelOptions& model,
                                 const DbViewOptions& views) {
  bool textured = false;
  for (const auto& t : o.textures) textured = textured || !t.empty();
  if (!textured) return;
  const ObjectDb source = render_source(o, views);
  auto sift = cv::SIFT::create(0, 3, model.sift_contrast);
  std::vector<ViewKeypoint> all;
  std::uint64_t seed = 1;
  for (int up = 0; up < 3; ++up) {
    Pose box_pose = Pose::Identity();
    box_pose.linear() = standing_on(up);
    box_pose.translation() = Eigen::Vector3d(0, 0, o.half_extents[up]);
    for (std::size_t e = 0; e < views.elevations_deg.size(); ++e)
      for (const double distance : views.distances_m)
        for (int k = 0; k < views.azimuths; ++k) {
          const double r = distance_of(o, distance);
          // Rings interleave their directions, so that the views of two rings differ.
          const double az =
              2 * std::numbers::pi * (k + 0.5 * static_cast<double>(e % 2)) / views.azimuths;
          const double el = views.elevations_deg[e] * std::numbers::pi / 180;
          const Eigen::Vector3d target = box_pose.translation();
          const Eigen::Vector3d eye =
              target + r * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                           std::sin(el));
          const auto kps = view_keypoints(o, source, box_pose, camera_at(eye, target), seed++,
                                          *sift, model.max_keypoints_per_face, views);
          all.insert(all.end(), kps.begin(), kps.end());
        }
  }
  if (all.empty()) return;
  std::vector<float> pts;
  std::vector<int> faces;
  cv::Mat descriptors;
  for (const auto& k : all) {
    pts.insert(pts.end(), {static_cast<float>(k.p.x()), static_cast<float>(k.p.y()),
                           static_cast<float>(k.p.z())});
    faces.push_back(k.face);
    descriptors.push_back(k.descriptor);
  }
  cv::Mat p(static_cast<int>(faces.size()), 3, CV_32F);
  std::copy(pts.begin(), pts.end(), p.ptr<float>());
  if (o.points.empty()) {
    o.points = p;
    o.faces = cv::Mat(faces, true);
    o.descriptors = descriptors;
  } else {
    o.points.push_back(p);
    o.faces.push_back(cv::Mat(faces, true));
    o.descriptors.push_back(descriptors);
  }
}

}  // namespace ksmc::scene
