#include "scene/imaging/verify.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/pixel_rays.hpp"
#include "scene/model/camera.hpp"

namespace ksmc::scene {
namespace {

/// The blur of a rendered or camera image besides ours, pixels: the renderer's 0.6 px Gaussian
/// and its 2 x 2 sub-pixel averaging (about 0.3 px).
constexpr double kImageBlurPx = 0.67;

/// Bilinear value at (x, y) of a CV_32F image (pixel centres at integers), clamped to its border.
double verify_bilinear(const cv::Mat& img, double x, double y) {
  x = std::clamp(x, 0.0, img.cols - 1.0);
  y = std::clamp(y, 0.0, img.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), img.cols - 2 < 0 ? 0 : img.cols - 2);
  const int y0 = std::min(static_cast<int>(y), img.rows - 2 < 0 ? 0 : img.rows - 2);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

/// Running sums of a face's (texture, image) value pairs.
struct PairSums {
  double n = 0, st = 0, si = 0, stt = 0, sii = 0, sti = 0;
  void add(double t, double i) {
    n += 1, st += t, si += i, stt += t * t, sii += i * i, sti += t * i;
  }
};

}  // namespace

std::string VerifyOptions::validate() const {
  if (!(blur_px >= 0 && blur_px <= 10))
    return fmt::format("blur: expected 0..10 px, got {}", blur_px);
  if (edge_px < 0 || edge_px > 8) return fmt::format("edge: expected 0..8 px, got {}", edge_px);
  if (min_face_pixels < 3) return "min_face_pixels: expected at least 3";
  if (!(min_texture_std >= 0)) return "min_texture_std: expected >= 0";
  if (!(depth_tol_m > 0)) return "depth_tol_m: expected a positive number";
  return {};
}

HypothesisVerifier::HypothesisVerifier(const Scene& rig, const std::vector<cv::Mat>& colour,
                                       const cv::Mat& depth, double depth_scale, const ObjectDb& db,
                                       const VerifyOptions& options)
    : options_(options), db_(&db) {
  const std::size_t views = std::min(colour.size(), rig.num_cameras());
  for (std::size_t c = 0; c < views; ++c) {
    cameras_.push_back(rig.camera_at(c));
    cv::Mat g;
    cv::cvtColor(colour[c], g, cv::COLOR_BGR2GRAY);
    g.convertTo(g, CV_32F);
    if (options_.blur_px > 0) cv::GaussianBlur(g, g, cv::Size(0, 0), options_.blur_px);
    grey_.push_back(g);
  }
  if (rig.depth && !depth.empty()) depth.convertTo(depth_m_, CV_32F, depth_scale);
  textures_.resize(db.objects.size());
  for (std::size_t o = 0; o < db.objects.size(); ++o)
    for (int f = 0; f < kBoxFaces; ++f) {
      const cv::Mat& t = db.objects[o].textures[static_cast<std::size_t>(f)];
      if (t.empty()) continue;
      cv::Mat g;
      cv::cvtColor(t, g, cv::COLOR_BGR2GRAY);
      g.convertTo(textures_[o][static_cast<std::size_t>(f)], CV_32F);
    }
}

VerifyScore HypothesisVerifier::score(int db_object, const Pose& sensor_from_object,
                                      const std::vector<VerifyBox>& accepted) const {
  VerifyScore out;
  if (db_object < 0 || static_cast<std::size_t>(db_object) >= textures_.size()) return out;
  const Eigen::Vector3d h = db_->objects[static_cast<std::size_t>(db_object)].half_extents;
  const auto& textures = textures_[static_cast<std::size_t>(db_object)];
  const double image_blur = std::hypot(kImageBlurPx, options_.blur_px);
  double weighted = 0;
  int agree = 0;
  for (std::size_t v = 0; v < cameras_.size(); ++v) {
    const Camera& cam = cameras_[v];
    const Pose cam_from_box = cam.T_sensor_camera.inverse() * sensor_from_object;
    const Pose box_from_cam = cam_from_box.inverse();
    const auto bounds = box_pixel_bounds(cam, cam_from_box, h);
    if (!bounds) continue;
    const int e = options_.edge_px;
    const int x0 = std::max(e, static_cast<int>(std::floor(bounds->min().x())));
    const int x1 = std::min(cam.width - 1 - e, static_cast<int>(std::ceil(bounds->max().x())));
    const int y0 = std::max(e, static_cast<int>(std::floor(bounds->min().y())));
    const int y1 = std::min(cam.height - 1 - e, static_cast<int>(std::ceil(bounds->max().y())));
    if (x1 < x0 || y1 < y0) continue;
    // The faces turned to this camera, their textures blurred to the image's scale there (a
    // texture pixel per image pixel from the box centre's depth).
    const Eigen::Vector3d eye = box_from_cam.translation();
    const double z_centre = cam_from_box.translation().z();
    std::array<cv::Mat, 6> tex;
    std::array<FaceFrame, 6> frame;
    for (int f = 0; f < kBoxFaces; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      frame[fi] = box_face(h, f);
      const int a = f / 2;
      const double s = f % 2 == 0 ? 1.0 : -1.0;
      if (textures[fi].empty() || s * eye[a] <= h[a]) continue;
      const double tex_per_m = textures[fi].cols / (2 * frame[fi].half_u);
      const double sigma = image_blur * tex_per_m * z_centre / cam.K(0, 0);
      if (sigma > 0.3)
        cv::GaussianBlur(textures[fi], tex[fi], cv::Size(0, 0), sigma);
      else
        tex[fi] = textures[fi];
    }
    std::vector<Pose> hide;  // box-from-camera of the accepted boxes
    std::vector<Eigen::Vector3d> hide_h;
    for (const auto& b : accepted) {
      hide.push_back((cam.T_sensor_camera.inverse() * b.sensor_from_object).inverse());
      hide_h.push_back(b.half_extents);
    }
    std::vector<cv::Point2f> px;
    for (int y = y0 - e; y <= y1 + e; ++y)
      for (int x = x0 - e; x <= x1 + e; ++x)
        px.emplace_back(static_cast<float>(x), static_cast<float>(y));
    const std::vector<Eigen::Vector3d> rays = pixel_rays(cam, px);
    const int row = x1 - x0 + 1 + 2 * e;
    auto ray_at = [&](int x, int y) -> const Eigen::Vector3d& {
      return rays[static_cast<std::size_t>((y - y0 + e) * row + (x - x0 + e))];
    };
    std::array<PairSums, 6> sums;
    const cv::Mat& grey = grey_[v];
    const bool with_depth = v == 0 && !depth_m_.empty();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector3d& ray = ray_at(x, y);
        double t = 0;
        const int f = first_face(box_from_cam, h, ray, t);
        if (f < 0) continue;
        bool keep = true;
        for (int k = 0; k < 4 && keep && e > 0; ++k) {
          const int dx = k == 0 ? e : k == 1 ? -e : 0, dy = k == 2 ? e : k == 3 ? -e : 0;
          double tk = 0;
          keep = first_face(box_from_cam, h, ray_at(x + dx, y + dy), tk) == f;
        }
        for (std::size_t j = 0; j < hide.size() && keep; ++j) {
          double tj = 0;
          keep = first_face(hide[j], hide_h[j], ray, tj) < 0 || tj > t;
        }
        if (!keep) continue;
        if (with_depth) {
          const float z = depth_m_.at<float>(y, x);
          if (z > 0) {
            ++out.depth_pixels;
            if (std::abs(z - t) <= options_.depth_tol_m) ++agree;
          }
        }
        const auto fi = static_cast<std::size_t>(f);
        if (tex[fi].empty()) continue;
        const FaceFrame& ff = frame[fi];
        const Eigen::Vector3d q = box_from_cam * (t * ray) - ff.centre;
        const double tx = (q.dot(ff.u_dir) / ff.half_u + 1) * 0.5 * tex[fi].cols - 0.5;
        const double ty = (q.dot(ff.v_dir) / ff.half_v + 1) * 0.5 * tex[fi].rows - 0.5;
        sums[fi].add(verify_bilinear(tex[fi], tx, ty), grey.at<float>(y, x));
      }
    for (const PairSums& s : sums) {
      if (s.n < options_.min_face_pixels) continue;
      const double mt = s.st / s.n, mi = s.si / s.n;
      const double vt = s.stt / s.n - mt * mt, vi = s.sii / s.n - mi * mi;
      if (!(vt >= options_.min_texture_std * options_.min_texture_std) || !(vi > 1e-6)) continue;
      const double ncc = (s.sti / s.n - mt * mi) / std::sqrt(vt * vi);
      weighted += s.n * ncc;
      out.pixels += static_cast<int>(s.n);
      ++out.faces;
    }
  }
  if (out.pixels > 0) out.similarity = weighted / out.pixels;
  if (out.depth_pixels > 0) out.depth_agree = static_cast<double>(agree) / out.depth_pixels;
  return out;
}

}  // namespace ksmc::scene
