// BOP import (SCENE_FORMAT.md, "BOP import"; docs/scene-import-bop.md): boxes from models_info,
// poses from scene_gt (OpenCV convention, mm -> m), the table frame, the scene.
#include "scene/datasets/bop_import.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "scene/datasets/bop_import_detail.hpp"
#include "scene/model/constant_name.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {

std::string BopImportOptions::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(table_margin_m) || table_margin_m < 0 || table_margin_m > detail::kMaxCoordinateM)
    return "table_margin_m: expected a number in [0, 1000] m";
  if (bad(table_half_thickness_m) || table_half_thickness_m < detail::kMinHalfExtentM ||
      table_half_thickness_m > detail::kMaxCoordinateM)
    return "table_half_thickness_m: expected a number in [1e-6, 1000] m";
  if (bad(min_visib_fract) || min_visib_fract < 0 || min_visib_fract > 1)
    return "min_visib_fract: expected a number in [0, 1]";
  if (bad(min_half_extent_m) || min_half_extent_m < detail::kMinHalfExtentM ||
      min_half_extent_m > 1)
    return "min_half_extent_m: expected a number in [1e-6, 1] m";
  if (width < 0 || height < 0 || width > 1000000 || height > 1000000 ||
      (width == 0) != (height == 0))
    return "width, height: expected both positive (at most 1000000) or both 0";
  if (bad(normal_tolerance_rad) || normal_tolerance_rad <= 0 || normal_tolerance_rad > 0.8)
    return "normal_tolerance_rad: expected a number in (0, 0.8] rad";
  if (bad(plane_warning_m) || plane_warning_m < 0) return "plane_warning_m: expected >= 0 m";
  if (table == BopTableSource::Given) {
    const Eigen::Matrix3d R = T_sensor_table.linear();
    if (!R.allFinite() || !T_sensor_table.translation().allFinite())
      return "T_sensor_table: not finite";
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        R.determinant() < 0)
      return "T_sensor_table: the rotation is not orthonormal within 1e-6";
    if (T_sensor_table.translation().cwiseAbs().maxCoeff() > detail::kMaxCoordinateM)
      return "T_sensor_table: translation out of range (|t| <= 1000 m)";
  }
  return {};
}

BopFile read_bop_file(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot read the file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return {path, buffer.str()};
}

namespace {

using bop::json;
using bop::JsonReader;

struct Body {
  bop::Instance inst;
  bop::ModelBox model;
  std::optional<double> visib;
  Pose box_c = Pose::Identity();  ///< box centre frame in the camera frame, metres
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

// The 8 corners of a box in the frame of its pose.
std::vector<Eigen::Vector3d> corners(const Pose& p, const Eigen::Vector3d& h) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i)
    out.push_back(p * Eigen::Vector3d((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                                      (i & 4 ? 1 : -1) * h.z()));
  return out;
}

// The lowest point of a box along unit direction n (camera frame).
double bottom_along(const Body& b, const Eigen::Vector3d& n) {
  const Eigen::Matrix3d& R = b.box_c.linear();
  double reach = 0;
  for (int k = 0; k < 3; ++k) reach += std::abs(R.col(k).dot(n)) * b.half[k];
  return n.dot(b.box_c.translation()) - reach;
}

// The table normal from the boxes alone (camera frame): the box axis (signed towards the camera)
// that the most boxes share within the tolerance; ties go to the axis pointing most "up" in the
// image and towards the camera. The result is the mean of the aligned axes.
Eigen::Vector3d estimate_normal(const std::vector<Body>& bodies, double tolerance_rad,
                                std::size_t& aligned_count) {
  const double cos_tol = std::cos(tolerance_rad);
  double best_score = -1;
  Eigen::Vector3d best = -Eigen::Vector3d::UnitY();
  aligned_count = 0;
  for (const Body& b : bodies) {
    const Eigen::Vector3d to_camera = -b.box_c.translation().normalized();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d n = b.box_c.linear().col(k);
      if (n.dot(to_camera) < 0) n = -n;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      std::size_t count = 0;
      for (const Body& o : bodies) {
        for (int j = 0; j < 3; ++j) {
          const Eigen::Vector3d a = o.box_c.linear().col(j);
          const double d = a.dot(n);
          if (std::abs(d) >= cos_tol) {
            sum += d < 0 ? Eigen::Vector3d(-a) : a;
            ++count;
            break;
          }
        }
      }
      // Count first; the tie-break term lies in [-2, 2], scaled below 1.
      const double score = static_cast<double>(count) +
                           0.2 * (n.dot(-Eigen::Vector3d::UnitY()) + n.dot(to_camera) + 2.0);
      if (score > best_score) {
        best_score = score;
        best = sum.normalized();
        aligned_count = count;
      }
    }
  }
  return best;
}

// A table frame (camera frame) with z = n and the plane through `height` along n; x is the
// camera x (or y) projected onto the plane. The origin is the foot point h*n.
Pose plane_frame(const Eigen::Vector3d& n, double height) {
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(n) * n;
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(n) * n;
  x.normalize();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = n.cross(x);
  T.linear().col(2) = n;
  T.translation() = height * n;
  return T;
}

std::string provenance(const BopFiles& files, const std::string& image,
                       const std::string& table_source, const std::vector<Body>& kept,
                       const json& skipped) {
  const auto name = [](const BopFile& f) { return f.given() ? json(f.name) : json(nullptr); };
  json objects = json::array();
  for (const Body& b : kept) {
    json o = {{"id", std::to_string(b.inst.index)}, {"obj_id", b.inst.obj_id}};
    if (b.visib) o["visib_fract"] = *b.visib;
    objects.push_back(o);
  }
  json p = {{"generator", "ksmc scene import-bop"},
            {"source",
             {{"scene_gt", files.scene_gt.name},
              {"models_info", files.models_info.name},
              {"scene_camera", name(files.scene_camera)},
              {"scene_gt_info", name(files.scene_gt_info)},
              {"camera", name(files.camera)},
              {"image", image}}},
            {"table", table_source},
            {"objects", objects},
            {"skipped", skipped}};
  return p.dump();
}

}  // namespace

BopImport import_bop(const BopFiles& files, const BopImportOptions& options) {
  if (const std::string bad = options.validate(); !bad.empty())
    throw SceneError("invalid option: " + bad);
  if (!files.scene_gt.given()) throw SceneError("no scene_gt.json given");
  if (!files.models_info.given()) throw SceneError("no models_info.json given");
  BopImport result;
  const JsonReader gt_reader(files.scene_gt.name);
  const json gt = detail::parse_json(files.scene_gt.text, files.scene_gt.name);
  const std::string key = bop::find_image(gt_reader, gt, options.image_id);
  result.image_id = key;
  const auto instances = bop::read_instances(gt_reader, gt, key);
  result.instances = instances.size();

  std::vector<std::optional<double>> visib(instances.size());
  if (files.scene_gt_info.given()) {
    const JsonReader r(files.scene_gt_info.name);
    const json info = detail::parse_json(files.scene_gt_info.text, files.scene_gt_info.name);
    visib = bop::read_visibility(r, info, bop::find_image(r, info, key), instances.size(),
                                 files.scene_gt.name);
  } else if (options.min_visib_fract > 0) {
    throw SceneError("min_visib_fract needs scene_gt_info.json (visib_fract)");
  }

  // Boxes: the model's bounding box, centre c = min + size/2 in the model frame (the model origin
  // is not always the box centre); pose (R_m2c, R_m2c c + t_m2c); mm -> m.
  const JsonReader mr(files.models_info.name);
  const json models = detail::parse_json(files.models_info.text, files.models_info.name);
  std::vector<Body> bodies;
  json skipped = json::array();
  std::vector<long long> warned_models;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const bop::Instance& inst = instances[i];
    const auto skip = [&](const std::string& why) {
      result.warnings.push_back(fmt::format("{}: {}: instance {} (obj_id {}) left out: {}",
                                            files.scene_gt.name, inst.path, inst.index, inst.obj_id,
                                            why));
      skipped.push_back({{"gt_index", inst.index}, {"obj_id", inst.obj_id}, {"reason", why}});
    };
    if (visib[i] && *visib[i] < options.min_visib_fract) {
      skip(fmt::format("visib_fract {:.3f} < {:g}", *visib[i], options.min_visib_fract));
      continue;
    }
    std::optional<bop::ModelBox> model;
    try {
      model = bop::read_model(mr, models, inst.obj_id);
    } catch (const SceneError& e) {
      if (!options.skip_unboxable) throw;
      skip(e.what());
      continue;
    }
    if (!model) {
      const std::string why =
          fmt::format("model {} is not in {}", inst.obj_id, files.models_info.name);
      if (!options.skip_unboxable)
        gt_reader.fail(detail::child(inst.path, "obj_id"),
                       why + " (--skip-unboxable leaves it out)");
      skip(why);
      continue;
    }
    Body b{inst, *model, visib[i]};
    const Eigen::Vector3d centre_m = (model->min_mm + model->size_mm / 2) / 1000.0;
    b.box_c.linear() = inst.R_m2c;
    b.box_c.translation() = inst.R_m2c * centre_m + inst.t_m2c_mm / 1000.0;
    b.half = model->size_mm / 2000.0;
    const bool first_time =
        std::find(warned_models.begin(), warned_models.end(), inst.obj_id) == warned_models.end();
    for (int a = 0; a < 3; ++a) {
      if (b.half[a] < options.min_half_extent_m) {
        if (first_time)
          result.warnings.push_back(
              fmt::format("{}: {}: size_{} is {:g} mm (a flat model): the box is {:g} mm thick",
                          files.models_info.name, inst.obj_id, "xyz"[a], model -> size_mm[a],
                          options.min_half_extent_m * 2000.0));
        b.half[a] = options.min_half_extent_m;
      }
    }
    // A model whose diameter is far below its box diagonal fills its box poorly (a sphere: 0.58).
    const double diagonal = model->size_mm.norm();
    if (first_time && model->diameter_mm > 0 && model->diameter_mm < 0.7 * diagonal)
      result.warnings.push_back(fmt::format(
          "{}: {}: not box-like (diameter {:.1f} mm, box diagonal {:.1f} mm): its bounding box "
          "over-approximates it",
          files.models_info.name, inst.obj_id, model->diameter_mm, diagonal));
    if (first_time) warned_models.push_back(inst.obj_id);
    bodies.push_back(b);
  }
  if (bodies.empty())
    throw SceneError(fmt::format("{}: {}: no objects to import ({} instances, all left out)",
                                 files.scene_gt.name, key, instances.size()));

  // Camera: K from scene_camera.json (else camera.json); size from cam_model, camera.json or the
  // options.
  Scene& scene = result.scene;
  std::optional<bop::ImageCamera> image_cam, dataset_cam;
  if (files.scene_camera.given()) {
    const JsonReader r(files.scene_camera.name);
    const json sc = detail::parse_json(files.scene_camera.text, files.scene_camera.name);
    image_cam = bop::read_image_camera(r, sc, bop::find_image(r, sc, key));
  }
  if (files.camera.given()) {
    const JsonReader r(files.camera.name);
    dataset_cam =
        bop::read_dataset_camera(r, detail::parse_json(files.camera.text, files.camera.name));
  }
  std::optional<Eigen::Matrix3d> K = image_cam ? image_cam->K : std::nullopt;
  if (!K && dataset_cam) K = dataset_cam->K;
  int width = image_cam ? image_cam->width : 0, height = image_cam ? image_cam->height : 0;
  if (width == 0 && dataset_cam) width = dataset_cam->width, height = dataset_cam->height;
  if (width == 0) width = options.width, height = options.height;
  scene.has_camera = K.has_value();
  if (K) {
    if (width == 0)
      throw SceneError(
          fmt::format("{}: {}: the image size is not in the file (cam_K has none): "
                      "give it (--image-size WIDTHxHEIGHT) or the dataset's "
                      "camera.json (--camera)",
                      files.scene_camera.name, key));
    scene.camera.K = *K;
    scene.camera.width = width;
    scene.camera.height = height;
  }

  // The table frame.
  Pose T_st = Pose::Identity();  // table -> sensor
  bool recentre = false;
  const std::optional<Pose> T_c_w = image_cam ? image_cam->T_c_w : std::nullopt;
  switch (options.table) {
    case BopTableSource::WorldFrame:
      if (!T_c_w)
        throw SceneError(fmt::format(
            "{}: {}: no cam_R_w2c/cam_t_w2c for the table frame: take it from the lowest object "
            "(--table-from-lowest) or give it (--table-transform)",
            files.scene_camera.given() ? files.scene_camera.name : std::string("scene_camera.json"),
            key));
      T_st = *T_c_w;
      result.table_source = "cam_R_w2c/cam_t_w2c (world z = 0)";
      if ((T_c_w->inverse().translation()).z() < 0)
        result.warnings.push_back(
            "the camera is below the world z = 0 plane: world z may not be the table normal "
            "(--table-from-lowest estimates it from the boxes)");
      break;
    case BopTableSource::Lowest: {
      Eigen::Vector3d n;
      if (T_c_w) {
        n = T_c_w->linear().col(2);
        result.table_source = "lowest object, normal world z (cam_R_w2c)";
      } else {
        std::size_t aligned = 0;
        n = estimate_normal(bodies, options.normal_tolerance_rad, aligned);
        result.table_source = fmt::format(
            "lowest object, normal from the box axes ({} of {} "
            "objects aligned)",
            aligned, bodies.size());
        if (aligned < 2)
          result.warnings.push_back("the table normal was guessed from a single object");
      }
      double h = bottom_along(bodies[0], n);
      for (const Body& b : bodies) h = std::min(h, bottom_along(b, n));
      T_st = plane_frame(n, h);
      recentre = true;
      break;
    }
    case BopTableSource::Given:
      T_st = options.T_sensor_table;
      result.table_source = "given";
      break;
  }

  // Objects in the table frame; the table covers their footprint plus the margin.
  const Pose table_from_sensor = T_st.inverse();
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  double min_z = 1e300;
  for (const Body& b : bodies)
    for (const auto& c : corners(table_from_sensor * b.box_c, b.half)) {
      lo = lo.cwiseMin(c.head<2>());
      hi = hi.cwiseMax(c.head<2>());
      min_z = std::min(min_z, c.z());
    }
  if (recentre) {
    Pose shift = Pose::Identity();
    shift.translation() << (lo + hi) / 2, 0;
    T_st = T_st * shift;
    hi -= (lo + hi) / 2;
    lo = -hi;
  }
  scene.table.T_sensor_table = T_st;
  const Eigen::Vector2d reach = lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
  scene.table.half_extents << reach.x() + options.table_margin_m,
      reach.y() + options.table_margin_m, options.table_half_thickness_m;
  if (min_z < -options.plane_warning_m)
    result.warnings.push_back(fmt::format(
        "a box reaches {:.1f} mm below the table plane (--table-from-lowest puts the plane under "
        "the lowest object)",
        -min_z * 1000));
  else if (min_z > options.plane_warning_m)
    result.warnings.push_back(fmt::format(
        "no box touches the table plane: the lowest is {:.1f} mm above it (--table-from-lowest "
        "puts the plane under the lowest object)",
        min_z * 1000));
  const Pose inv = T_st.inverse();
  for (const Body& b : bodies) {
    SceneObject o;
    o.id = std::to_string(b.inst.index);
    o.constant = mln_constant_for_id(o.id);
    o.cls = fmt::format("obj_{:06d}", b.inst.obj_id);
    o.half_extents = b.half;
    o.pose_table = inv * b.box_c;
    if (o.pose_table.translation().cwiseAbs().maxCoeff() > detail::kMaxCoordinateM)
      gt_reader.fail(b.inst.path, fmt::format("in the table frame the box centre is out of range "
                                              "(|t| <= {:g} m per axis)",
                                              detail::kMaxCoordinateM));
    // Re-orthonormalize after the products (the scene format checks to 1e-6).
    o.pose_table.linear() =
        Eigen::Quaterniond(o.pose_table.linear()).normalized().toRotationMatrix();
    scene.objects.push_back(std::move(o));
  }
  scene.provenance_json = provenance(files, key, result.table_source, bodies, skipped);
  return result;
}

}  // namespace ksmc::scene
