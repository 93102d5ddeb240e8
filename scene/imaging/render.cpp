#include "scene/imaging/render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/texture.hpp"

namespace ksmc::scene {
namespace {

constexpr int kTableBox = 0;  // box 0 is the table, boxes 1.. the scene objects

struct RayBox {
  Eigen::Vector3d half;
  Eigen::Isometry3d table_from_box;  // box frame -> table frame
  Eigen::Vector3d origin;            // camera centre in the box frame
  Eigen::Matrix3d dir_from_camera;   // camera-frame ray direction -> box frame
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  int box = -1;
  int face = -1;
};

/// The entry distance t (ray o + t d, camera-frame z = t) and the entered face.
bool intersect(const RayBox& b, const Eigen::Vector3d& d_cam, double& t, int& face) {
  return ray_box_entry(b.origin, b.dir_from_camera * d_cam, b.half, t, face);
}

/// Where a sub-pixel samples its texture: texture id and coordinates.
struct Sample {
  int texture = -1;
  float x = 0, y = 0;
  float shade = 1;
};

struct Textures {
  std::vector<cv::Mat> images;
  std::vector<int> of_face;       // (box * 6 + face) -> texture id, -1 = plain colour
  std::vector<cv::Scalar> plain;  // per box
};

Textures gather_textures(const Scene& scene, const ObjectDb& db, const std::vector<int>& dbi,
                         const RenderOptions& o) {
  Textures t;
  const std::size_t boxes = scene.objects.size() + 1;
  t.of_face.assign(boxes * kBoxFaces, -1);
  cv::RNG rng(o.seed * 31 + 5);
  t.images.push_back(procedural_cloth(o.seed, 512, 512));  // the table cloth
  t.of_face[kTableBox * kBoxFaces + 4] = 0;                // the table top (+z)
  t.plain.emplace_back(70, 90, 110);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const int g = rng.uniform(110, 200);
    t.plain.emplace_back(g, g, g);
    if (dbi[i] < 0) continue;
    for (int f = 0; f < kBoxFaces; ++f) {
      const cv::Mat& tex = db.objects[static_cast<std::size_t>(dbi[i])].textures[f];
      if (tex.empty()) continue;
      t.of_face[(i + 1) * kBoxFaces + f] = static_cast<int>(t.images.size());
      t.images.push_back(tex);
    }
  }
  return t;
}

std::vector<RayBox> ray_boxes(const Scene& scene, const Pose& table_from_camera) {
  std::vector<RayBox> boxes;
  auto add = [&](const Eigen::Vector3d& half, const Pose& pose) {
    RayBox b;
    b.half = half;
    b.table_from_box = pose;
    const Pose box_from_camera = pose.inverse() * table_from_camera;
    b.origin = box_from_camera.translation();
    b.dir_from_camera = box_from_camera.linear();
    boxes.push_back(b);
  };
  add(scene.table.half_extents, scene.table_box_pose());
  for (const auto& obj : scene.objects) add(obj.half_extents, obj.pose_table);
  return boxes;
}

/// Draws every sample's texture into `img` (sub-pixel resolution) with cv::remap over the
/// bounding rectangle of the samples of each texture.
void draw_textures(const std::vector<Sample>& samples, const Textures& tex, cv::Mat& img) {
  const int w = img.cols, h = img.rows;
  std::vector<cv::Rect> bbox(tex.images.size());
  std::vector<bool> used(tex.images.size(), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int t = samples[static_cast<std::size_t>(y) * w + x].texture;
      if (t < 0) continue;
      const cv::Rect px(x, y, 1, 1);
      bbox[t] = used[t] ? (bbox[t] | px) : px;
      used[t] = true;
    }
  for (std::size_t t = 0; t < tex.images.size(); ++t) {
    if (!used[t]) continue;
    const cv::Rect r = bbox[t];
    cv::Mat mx(r.size(), CV_32F, cv::Scalar(-1e6)), my(r.size(), CV_32F, cv::Scalar(-1e6));
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x) {
        const Sample& s = samples[static_cast<std::size_t>(y + r.y) * w + (x + r.x)];
        if (s.texture != static_cast<int>(t)) continue;
        mx.at<float>(y, x) = s.x;
        my.at<float>(y, x) = s.y;
      }
    cv::Mat roi = img(r);
    cv::remap(tex.images[t], roi, mx, my, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }
}

}  // namespace

std::string RenderOptions::validate() const {
  if (supersample < 1 || supersample > 4)
    return fmt::format("supersample: expected 1..4, got {}", supersample);
  if (!(noise_sigma >= 0 && noise_sigma <= 50))
    return fmt::format("noise: expected 0..50 grey levels, got {}", noise_sigma);
  if (!(blur_sigma >= 0 && blur_sigma <= 5))
    return fmt::format("blur: expected 0..5 pixels, got {}", blur_sigma);
  if (!(table_px_per_m > 0)) return "table_px_per_m: expected a positive number";
  return {};
}

std::vector<int> database_objects_of(const Scene& scene, const ObjectDb& db) {
  std::vector<int> out;
  for (const auto& o : scene.objects) {
    int i = db.find(o.cls);
    if (i < 0) i = db.find(o.id);
    out.push_back(i);
  }
  return out;
}

Rendering render_scene(const Scene& scene, const ObjectDb& db, const RenderOptions& options) {
  if (const std::string bad = options.validate(); !bad.empty())
    throw ImagingError("invalid render option: " + bad);
  if (scene.num_cameras() == 0) throw ImagingError("the scene has no camera to render into");
  const std::vector<int> dbi = database_objects_of(scene, db);
  const Textures tex = gather_textures(scene, db, dbi, options);
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, 1.0).normalized();
  Rendering out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    out.visibility.push_back({scene.objects[i].id, dbi[i], 0, 0});
  const int ss = options.supersample;
  for (std::size_t c = 0; c < scene.num_cameras(); ++c) {
    const Camera& cam = scene.camera_at(c);
    const Pose table_from_camera = scene.table.T_sensor_table.inverse() * cam.T_sensor_camera;
    std::vector<RayBox> boxes = ray_boxes(scene, table_from_camera);
    const int w = cam.width * ss, h = cam.height * ss;
    const Eigen::Matrix3d K_inv = cam.K.inverse();
    std::vector<Sample> samples(static_cast<std::size_t>(w) * h);
    cv::Mat backdrop = procedural_backdrop(options.seed * 7 + c + 1, w, h, {150, 160, 150});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        // Sub-pixel centre in the camera's pixel coordinates (pixel centres at integers).
        const Eigen::Vector3d d =
            K_inv * Eigen::Vector3d((x + 0.5) / ss - 0.5, (y + 0.5) / ss - 0.5, 1.0);
        Hit hit;
        for (std::size_t b = 0; b < boxes.size(); ++b) {
          double t = 0;
          int face = -1;
          if (!intersect(boxes[b], d, t, face)) continue;
          if (c == 0 && b > 0) ++out.visibility[b - 1].footprint_px;
          if (t < hit.t) hit = {t, static_cast<int>(b), face};
        }
        Sample& s = samples[static_cast<std::size_t>(y) * w + x];
        if (hit.box < 0) {
          s.texture = -2;  // backdrop
          continue;
        }
        if (c == 0 && hit.box > 0)
          ++out.visibility[static_cast<std::size_t>(hit.box) - 1].visible_px;
        const RayBox& b = boxes[static_cast<std::size_t>(hit.box)];
        const FaceFrame f = box_face(b.half, hit.face);
        const Eigen::Vector3d p = b.origin + hit.t * (b.dir_from_camera * d);
        const Eigen::Vector3d n_table = b.table_from_box.linear() * f.normal;
        s.shade = static_cast<float>(0.6 + 0.4 * std::max(0.0, n_table.dot(light)));
        s.texture = tex.of_face[static_cast<std::size_t>(hit.box) * kBoxFaces + hit.face];
        if (s.texture < 0) {
          s.texture = -3 - hit.box;  // plain colour of the box
          continue;
        }
        const cv::Mat& img = tex.images[static_cast<std::size_t>(s.texture)];
        if (hit.box == kTableBox) {  // the cloth repeats over the table top
          const Eigen::Vector3d pt = b.table_from_box * p;
          const double u = pt.x() * options.table_px_per_m, v = -pt.y() * options.table_px_per_m;
          s.x = static_cast<float>(u - img.cols * std::floor(u / img.cols));
          s.y = static_cast<float>(v - img.rows * std::floor(v / img.rows));
          s.x = std::min(s.x, static_cast<float>(img.cols - 1));
          s.y = std::min(s.y, static_cast<float>(img.rows - 1));
        } else {
          s.x = static_cast<float>(((p.dot(f.u_dir) / f.half_u) + 1) / 2 * img.cols - 0.5);
          s.y = static_cast<float>(((p.dot(f.v_dir) / f.half_v) + 1) / 2 * img.rows - 0.5);
        }
      }
    cv::Mat img = backdrop.clone();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Sample& s = samples[static_cast<std::size_t>(y) * w + x];
        if (s.texture <= -3) {
          const cv::Scalar& col = tex.plain[static_cast<std::size_t>(-3 - s.texture)];
          img.at<cv::Vec3b>(y, x) =
              cv::Vec3b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                        cv::saturate_cast<uchar>(col[2]));
        }
      }
    draw_textures(samples, tex, img);
    cv::Mat shade(h, w, CV_32F);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        shade.at<float>(y, x) = samples[static_cast<std::size_t>(y) * w + x].shade;
    cv::Mat f32;
    img.convertTo(f32, CV_32FC3);
    cv::Mat shade3;
    cv::merge(std::vector<cv::Mat>{shade, shade, shade}, shade3);
    f32 = f32.mul(shade3);
    cv::Mat small;
    cv::resize(f32, small, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
    if (options.blur_sigma > 0) cv::GaussianBlur(small, small, cv::Size(0, 0), options.blur_sigma);
    cv::RNG rng(options.seed * 1000003 + c);
    if (options.noise_sigma > 0) {
      cv::Mat noise(small.size(), CV_32FC3);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
      small += noise;
    }
    RenderedView view;
    view.camera_id = cam.id.empty() ? fmt::format("camera{}", c) : cam.id;
    small.convertTo(view.colour, CV_8UC3);
    if (scene.depth && scene.depth->camera == c) {  // one ray through each pixel centre
      view.depth = cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(0));
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
          const Eigen::Vector3d d = K_inv * Eigen::Vector3d(x, y, 1.0);
          double m = std::numeric_limits<double>::infinity();
          for (const auto& b : boxes) {
            double t = 0;
            int face = -1;
            if (intersect(b, d, t, face)) m = std::min(m, t);
          }
          if (!std::isfinite(m)) continue;
          if (options.depth_noise) m += rng.gaussian(scene.depth->sigma_m(m));
          view.depth.at<std::uint16_t>(y, x) =
              cv::saturate_cast<std::uint16_t>(std::lround(m * 1000.0));
        }
    }
    out.views.push_back(std::move(view));
  }
  return out;
}

}  // namespace ksmc::scene
