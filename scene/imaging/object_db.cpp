#include "scene/imaging/object_db.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/texture.hpp"

namespace ksmc::scene {
namespace {

/// The views of a face texture that its keypoints are taken from (x and y scale): as it is,
/// half size, and half size seen at 60 degrees about either axis (one axis shortened to a
/// half again). The paper's database comes from stereo images of the object from all sides.
constexpr std::array<std::array<double, 2>, 5> kDbViews{
    {{1.0, 1.0}, {0.5, 0.5}, {0.25, 0.5}, {0.5, 0.25}, {0.7, 0.7}}};

}  // namespace

int ObjectDb::find(const std::string& name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

std::size_t ObjectDb::num_keypoints() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += static_cast<std::size_t>(o.num_keypoints());
  return n;
}

DbObject make_db_object(const std::string& name, const std::string& cls,
                        const Eigen::Vector3d& half_extents, const std::array<cv::Mat, 6>& textures,
                        const ModelOptions& options) {
  if (!(half_extents.minCoeff() > 0) || !half_extents.allFinite())
    throw ImagingError(fmt::format("object '{}': half extents must be positive, got [{}, {}, {}]",
                                   name, half_extents.x(), half_extents.y(), half_extents.z()));
  DbObject o;
  o.name = name;
  o.cls = cls;
  o.half_extents = half_extents;
  auto sift = cv::SIFT::create(0, 3, options.sift_contrast);
  std::vector<float> pts;
  std::vector<int> faces;
  cv::Mat descriptors;
  for (int f = 0; f < kBoxFaces; ++f) {
    const cv::Mat& tex = textures[f];
    if (tex.empty()) continue;
    if (tex.type() != CV_8UC3)
      throw ImagingError(fmt::format("object '{}' face {}: expected an 8-bit colour texture", name,
                                     box_face_name(f)));
    o.textures[f] = tex;
    cv::Mat grey;
    cv::cvtColor(tex, grey, cv::COLOR_BGR2GRAY);
    const FaceFrame frame = box_face(half_extents, f);
    // The keypoints of the first view (the texture as it is) in texture pixels: a keypoint of a
    // smaller view that is the same blob takes its position, which is the more precise one (a
    // face point is then one place in every view; docs/scene-detect.md "Object database").
    std::vector<cv::KeyPoint> full;
    for (const auto& view : kDbViews) {
      if (!options.texture_views) break;
      // The face as a camera sees it from further away (scale) and obliquely (one axis
      // shortened): warp, smooth what is shrunk, detect, and take the keypoints back.
      const double sx = view[0], sy = view[1];
      // Pixel centres: texture x maps to (x + 0.5) sx - 0.5.
      cv::Mat A = (cv::Mat_<double>(2, 3) << sx, 0, 0.5 * sx - 0.5, 0, sy, 0.5 * sy - 0.5);
      const cv::Size size(std::max(8, static_cast<int>(std::lround(tex.cols * sx))),
                          std::max(8, static_cast<int>(std::lround(tex.rows * sy))));
      cv::Mat src = grey, warped;
      if (sx < 1 || sy < 1)
        cv::GaussianBlur(grey, src, cv::Size(0, 0), std::max(0.01, 0.5 / sx - 0.5),
                         std::max(0.01, 0.5 / sy - 0.5));
      cv::warpAffine(src, warped, A, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      std::vector<cv::KeyPoint> kps;
      sift->detect(warped, kps);
      // The strongest first.
      std::stable_sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
        return a.response > b.response;
      });
      if (static_cast<int>(kps.size()) > options.max_keypoints_per_face)
        kps.resize(static_cast<std::size_t>(options.max_keypoints_per_face));
      cv::Mat d;
      sift->compute(warped, kps, d);
      const bool first = full.empty() && sx == 1 && sy == 1;
      for (const auto& k : kps) {
        cv::Point2f t((k.pt.x + 0.5F) / static_cast<float>(sx) - 0.5F,
                      (k.pt.y + 0.5F) / static_cast<float>(sy) - 0.5F);
        if (first) {
          full.emplace_back(t, k.size);
        } else {
          const float size = k.size / static_cast<float>(std::sqrt(sx * sy));
          const float reach = std::max(1.0F, 0.15F * size);
          float best = reach * reach;
          cv::Point2f snapped = t;
          for (const auto& q : full) {
            const float d2 = (q.pt.x - t.x) * (q.pt.x - t.x) + (q.pt.y - t.y) * (q.pt.y - t.y);
            if (d2 <= best && q.size > 0.6F * size && q.size < 1.6F * size) {
              best = d2;
              snapped = q.pt;
            }
          }
          t = snapped;
        }
        const Eigen::Vector3d p = face_point(frame, t.x, t.y, tex.cols, tex.rows);
        pts.insert(pts.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())});
        faces.push_back(f);
      }
      if (!d.empty()) descriptors.push_back(d);
    }
  }
  o.points = cv::Mat(static_cast<int>(faces.size()), 3, CV_32F);
  std::copy(pts.begin(), pts.end(), o.points.ptr<float>());
  o.faces = cv::Mat(faces, true);
  o.descriptors = descriptors.empty() ? cv::Mat(0, 128, CV_32F) : descriptors;
  return o;
}

std::array<cv::Mat, 6> procedural_faces(const Eigen::Vector3d& half_extents, std::uint64_t seed,
                                        double px_per_m) {
  std::array<cv::Mat, 6> out;
  for (int f = 0; f < kBoxFaces; ++f) {
    const auto size = face_texture_size(box_face(half_extents, f), px_per_m);
    out[f] = procedural_texture(seed * 8 + static_cast<std::uint64_t>(f), size[0], size[1]);
  }
  return out;
}

}  // namespace ksmc::scene
