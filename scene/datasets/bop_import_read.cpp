// Reading the BOP files (SCENE_FORMAT.md, "BOP import"): typed values with located errors. BOP
// files carry dataset-specific extra keys (obj_bb, max_x, view_level, ...): unknown keys are
// ignored, unlike in scene files.
#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "scene/datasets/bop_import_detail.hpp"

namespace ksmc::scene::bop {
namespace {

using detail::child;
using detail::element;
using detail::json_type_name;

// BOP stores rotations as float32; anything farther from orthonormal than this is not a rotation.
constexpr double kRotationTolerance = 1e-3;

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string strip_zeros(const std::string& s) {
  const auto nz = s.find_first_not_of('0');
  return nz == std::string::npos ? "0" : s.substr(nz);
}

// The nearest rotation to a float32 rotation matrix (SVD), after checking that it is one.
Eigen::Matrix3d rotation(const JsonReader& r, const json& v, const std::string& path) {
  const auto m = r.numbers(v, path, 9);
  Eigen::Matrix3d rot;
  rot << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];  // row-major
  const double err = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > kRotationTolerance)
    r.fail(path,
           fmt::format("not a rotation matrix (max |R^T R - I| = {:.3g}, tolerance 1e-3)", err));
  if (rot.determinant() < 0) r.fail(path, "not a rotation (determinant -1: a reflection)");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(rot, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// Three numbers in mm, each within the range a scene file accepts once in metres.
Eigen::Vector3d translation_mm(const JsonReader& r, const json& v, const std::string& path) {
  const Eigen::Vector3d t = r.vec3(v, path);
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > detail::kMaxCoordinateM * 1000.0)
      r.fail(element(path, static_cast<std::size_t>(i)),
             fmt::format("{:g} mm is out of range (|value| <= {:g} mm)", t[i],
                         detail::kMaxCoordinateM * 1000.0));
  return t;
}

Eigen::Matrix3d pinhole(const JsonReader& r, double fx, double fy, double cx, double cy,
                        const std::string& path) {
  if (!(fx > 0 && fy > 0)) r.fail(path, "focal lengths fx and fy must be positive");
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

const json& image_entry(const JsonReader& r, const json& root, const std::string& key) {
  if (!root.is_object())
    r.fail("", fmt::format("expected an object keyed by image id, got {}", json_type_name(root)));
  return r.required(root, "", key.c_str());
}

}  // namespace

std::string find_image(const JsonReader& r, const json& root, const std::string& wanted) {
  if (!root.is_object())
    r.fail("", fmt::format("expected an object keyed by image id, got {}", json_type_name(root)));
  if (root.empty()) r.fail("", "no images");
  if (wanted.empty()) {
    if (root.size() == 1) return root.begin().key();
    // In numeric order (the JSON object keeps them sorted as strings: 0, 1, 10, 2).
    std::vector<std::string> sorted;
    for (const auto& [key, value] : root.items()) sorted.push_back(key);
    std::stable_sort(sorted.begin(), sorted.end(), [](const std::string& a, const std::string& b) {
      if (all_digits(a) && all_digits(b) && strip_zeros(a).size() != strip_zeros(b).size())
        return strip_zeros(a).size() < strip_zeros(b).size();
      return a < b;
    });
    std::string keys;
    for (std::size_t n = 0; n < sorted.size(); ++n) {
      if (n == 8) {
        keys += ", ...";
        break;
      }
      keys += (keys.empty() ? "" : ", ") + sorted[n];
    }
    r.fail("", fmt::format("{} images ({}): choose one with --image", root.size(), keys));
  }
  if (root.contains(wanted)) return wanted;
  if (all_digits(wanted)) {
    for (const auto& [key, value] : root.items())
      if (all_digits(key) && strip_zeros(key) == strip_zeros(wanted)) return key;
  }
  r.fail("", fmt::format("no image \"{}\" (the file has {} image{})", wanted, root.size(),
                         root.size() == 1 ? "" : "s"));
}

std::vector<Instance> read_instances(const JsonReader& r, const json& root,
                                     const std::string& key) {
  const json& list = image_entry(r, root, key);
  if (!list.is_array())
    r.fail(key, fmt::format("expected an array of ground-truth instances, got {}",
                            json_type_name(list)));
  std::vector<Instance> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = element(key, i);
    const json& e = list[i];
    if (!e.is_object()) r.fail(path, fmt::format("expected an object, got {}", json_type_name(e)));
    Instance inst;
    inst.index = i;
    inst.path = path;
    const json& id = r.required(e, path, "obj_id");
    if (!id.is_number_integer() || id.get<long long>() < 0)
      r.fail(child(path, "obj_id"), "expected a non-negative integer");
    inst.obj_id = id.get<long long>();
    inst.R_m2c = rotation(r, r.required(e, path, "cam_R_m2c"), child(path, "cam_R_m2c"));
    inst.t_m2c_mm = translation_mm(r, r.required(e, path, "cam_t_m2c"), child(path, "cam_t_m2c"));
    out.push_back(inst);
  }
  return out;
}

std::optional<ModelBox> read_model(const JsonReader& r, const json& root, long long obj_id) {
  if (!root.is_object())
    r.fail("", fmt::format("expected an object keyed by object id, got {}", json_type_name(root)));
  const std::string key = std::to_string(obj_id);
  const json* e = JsonReader::optional(root, key.c_str());
  if (e == nullptr) return std::nullopt;
  if (!e->is_object()) r.fail(key, fmt::format("expected an object, got {}", json_type_name(*e)));
  ModelBox box;
  // Per axis two of min, size and max give the box (BOP writes min and size).
  for (int a = 0; a < 3; ++a) {
    const char axis = "xyz"[a];
    const std::string kmin = fmt::format("min_{}", axis), ksize = fmt::format("size_{}", axis),
                      kmax = fmt::format("max_{}", axis);
    const json* vmin = JsonReader::optional(*e, kmin.c_str());
    const json* vsize = JsonReader::optional(*e, ksize.c_str());
    const json* vmax = JsonReader::optional(*e, kmax.c_str());
    const auto num = [&](const json* v, const std::string& k) {
      return v == nullptr ? std::optional<double>() : r.number(*v, child(key, k.c_str()));
    };
    const auto mn = num(vmin, kmin), sz = num(vsize, ksize), mx = num(vmax, kmax);
    if (sz && *sz < 0) r.fail(child(key, ksize.c_str()), fmt::format("negative size {:g} mm", *sz));
    if (mn && sz) {
      box.min_mm[a] = *mn;
      box.size_mm[a] = *sz;
    } else if (mn && mx) {
      if (*mx < *mn) r.fail(child(key, kmax.c_str()), fmt::format("{} < {}", kmax, kmin));
      box.min_mm[a] = *mn;
      box.size_mm[a] = *mx - *mn;
    } else if (sz && mx) {
      box.min_mm[a] = *mx - *sz;
      box.size_mm[a] = *sz;
    } else {
      r.fail(child(key, (mn ? ksize : kmin).c_str()),
             fmt::format("missing (a box needs min_{0} and size_{0}, or max_{0})", axis));
    }
    for (double v : {box.min_mm[a], box.min_mm[a] + box.size_mm[a]})
      if (std::abs(v) > detail::kMaxCoordinateM * 1000.0)
        r.fail(child(key, kmin.c_str()), fmt::format("the box reaches {:g} mm: out of range", v));
  }
  if (const json* d = JsonReader::optional(*e, "diameter"))
    box.diameter_mm = r.number(*d, child(key, "diameter"));
  if (const json* s = JsonReader::optional(*e, "symmetries_continuous"))
    box.continuous_symmetry = s->is_array() && !s->empty();
  return box;
}

ImageCamera read_image_camera(const JsonReader& r, const json& root, const std::string& key) {
  const json& e = image_entry(r, root, key);
  if (!e.is_object()) r.fail(key, fmt::format("expected an object, got {}", json_type_name(e)));
  ImageCamera cam;
  cam.path = key;
  const json* k = JsonReader::optional(e, "cam_K");
  const json* model = JsonReader::optional(e, "cam_model");
  if (k != nullptr && model != nullptr) r.fail(key, "both cam_K and cam_model: expected one");
  if (k != nullptr) {
    const std::string kp = child(key, "cam_K");
    const auto m = r.numbers(*k, kp, 9);
    if (m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
      r.fail(kp, "expected a pinhole matrix with last row 0 0 1 and K[3] = 0");
    cam.K = pinhole(r, m[0], m[4], m[2], m[5], kp);
    (*cam.K)(0, 1) = m[1];  // skew, kept
  } else if (model != nullptr) {
    // BOP24 (H3): {projection_model_type, image_width, image_height, projection_params}.
    const std::string mp = child(key, "cam_model");
    if (!model->is_object()) r.fail(mp, "expected an object");
    const std::string type = r.string(r.required(*model, mp, "projection_model_type"),
                                      child(mp, "projection_model_type"));
    std::string upper = type;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (upper.find("PINHOLE") == std::string::npos && upper.find("LINEAR") == std::string::npos)
      r.fail(child(mp, "projection_model_type"),
             fmt::format("camera model \"{}\" not supported yet (only pinhole cameras)", type));
    cam.width = r.positive_int(r.required(*model, mp, "image_width"), child(mp, "image_width"));
    cam.height = r.positive_int(r.required(*model, mp, "image_height"), child(mp, "image_height"));
    const std::string pp = child(mp, "projection_params");
    const auto p = r.number_list(r.required(*model, mp, "projection_params"), pp);
    if (p.size() != 4)
      r.fail(pp, fmt::format("expected 4 numbers (fx, fy, cx, cy) for a pinhole camera, got {}",
                             p.size()));
    cam.K = pinhole(r, p[0], p[1], p[2], p[3], pp);
  } else {
    r.fail(child(key, "cam_K"), "missing (neither cam_K nor cam_model)");
  }
  const json* rw = JsonReader::optional(e, "cam_R_w2c");
  const json* tw = JsonReader::optional(e, "cam_t_w2c");
  if ((rw == nullptr) != (tw == nullptr))
    r.fail(child(key, rw == nullptr ? "cam_R_w2c" : "cam_t_w2c"),
           fmt::format("missing (the entry has {} without it)",
                       rw == nullptr ? "cam_t_w2c" : "cam_R_w2c"));
  if (rw != nullptr) {
    Pose T = Pose::Identity();
    T.linear() = rotation(r, *rw, child(key, "cam_R_w2c"));
    T.translation() = translation_mm(r, *tw, child(key, "cam_t_w2c")) / 1000.0;
    cam.T_c_w = T;
  }
  return cam;
}

ImageCamera read_dataset_camera(const JsonReader& r, const json& root) {
  r.expect_object(root, "",
                  {"width", "height", "fx", "fy", "cx", "cy", "depth_scale", "camera_name"});
  ImageCamera cam;
  cam.width = r.positive_int(r.required(root, "", "width"), "width");
  cam.height = r.positive_int(r.required(root, "", "height"), "height");
  const json* fx = JsonReader::optional(root, "fx");
  const json* fy = JsonReader::optional(root, "fy");
  const json* cx = JsonReader::optional(root, "cx");
  const json* cy = JsonReader::optional(root, "cy");
  if (fx && fy && cx && cy)
    cam.K = pinhole(r, r.number(*fx, "fx"), r.number(*fy, "fy"), r.number(*cx, "cx"),
                    r.number(*cy, "cy"), "fx");
  return cam;
}

std::vector<std::optional<double>> read_visibility(const JsonReader& r, const json& root,
                                                   const std::string& key, std::size_t count,
                                                   const std::string& gt_name) {
  const json& list = image_entry(r, root, key);
  if (!list.is_array()) r.fail(key, fmt::format("expected an array, got {}", json_type_name(list)));
  if (list.size() != count)
    r.fail(key, fmt::format("{} entries, but {} has {} instances for this image (the lists are "
                            "parallel)",
                            list.size(), gt_name, count));
  std::vector<std::optional<double>> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = element(key, i);
    if (!list[i].is_object())
      r.fail(path, fmt::format("expected an object, got {}", json_type_name(list[i])));
    const json* v = JsonReader::optional(list[i], "visib_fract");
    if (v == nullptr) {
      out.emplace_back();
      continue;
    }
    const double f = r.number(*v, child(path, "visib_fract"));
    if (f < 0 || f > 1) r.fail(child(path, "visib_fract"), fmt::format("{:g} is not in [0, 1]", f));
    out.emplace_back(f);
  }
  return out;
}

}  // namespace ksmc::scene::bop
