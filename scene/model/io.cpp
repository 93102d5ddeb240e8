#include "scene/model/io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "scene/model/constant_name.hpp"
#include "scene/model/json_read.hpp"

namespace ksmc::scene {
namespace {

using detail::child;
using detail::element;
using detail::json;
using detail::JsonReader;

void read_camera(const JsonReader& r, const json& v, Camera& cam,
                 const std::string& path = "camera", bool in_rig = false) {
  if (in_rig)
    r.expect_object(
        v, path,
        {"id", "width", "height", "K", "dist", "keypoint_sigma_px", "image", "T_sensor_camera"});
  else
    r.expect_object(v, path, {"width", "height", "K", "dist", "keypoint_sigma_px", "image"});
  if (in_rig) {
    cam.id = r.string(r.required(v, path, "id"), child(path, "id"));
    if (cam.id.empty()) r.fail(child(path, "id"), "empty id");
    if (const json* t = JsonReader::optional(v, "T_sensor_camera"))
      cam.T_sensor_camera = r.pose(*t, child(path, "T_sensor_camera"));
  }
  cam.width = r.positive_int(r.required(v, path, "width"), child(path, "width"));
  cam.height = r.positive_int(r.required(v, path, "height"), child(path, "height"));
  const auto k = r.numbers(r.required(v, path, "K"), child(path, "K"), 9);
  cam.K << k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8];
  if (!(k[0] > 0 && k[4] > 0))
    r.fail(child(path, "K"), "focal lengths K[0] and K[4] must be positive");
  if (k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    r.fail(child(path, "K"), "expected a pinhole matrix with last row 0 0 1 and K[3] = 0");
  for (std::size_t i : {0, 1, 2, 4, 5})
    (void)r.in_range(r.required(v, path, "K")[i], element(child(path, "K"), i), -detail::kMaxPixels,
                     detail::kMaxPixels, "px");
  if (const json* d = JsonReader::optional(v, "dist")) {
    cam.dist = r.number_list(*d, child(path, "dist"));
    const std::size_t n = cam.dist.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      r.fail(child(path, "dist"),
             fmt::format("expected 0, 4, 5, 8, 12 or 14 coefficients (OpenCV), got {}", n));
  }
  if (const json* s = JsonReader::optional(v, "keypoint_sigma_px")) {
    const std::string sp = child(path, "keypoint_sigma_px");
    (void)r.numbers(*s, sp, 2);
    (void)r.positive((*s)[0], element(sp, 0));
    (void)r.positive((*s)[1], element(sp, 1));
    // Beyond these the likelihood's 1/sigma^2 overflows or every keypoint is meaningless.
    cam.sigma_x_px = r.in_range((*s)[0], element(sp, 0), 1e-6, 1e6, "px");
    cam.sigma_y_px = r.in_range((*s)[1], element(sp, 1), 1e-6, 1e6, "px");
  }
  if (const json* im = JsonReader::optional(v, "image"))
    cam.image = r.string(*im, child(path, "image"));
}

void read_table(const JsonReader& r, const json& v, Table& table, bool& has_transform) {
  const std::string path = "table";
  r.expect_object(v, path, {"T_sensor_table", "half_extents", "id"});
  if (const json* t = JsonReader::optional(v, "T_sensor_table")) {
    table.T_sensor_table = r.pose(*t, child(path, "T_sensor_table"));
    has_transform = true;
  }
  if (const json* h = JsonReader::optional(v, "half_extents")) {
    table.half_extents = r.positive_vec3(*h, child(path, "half_extents"));
  }
  if (const json* id = JsonReader::optional(v, "id")) {
    table.id = r.string(*id, child(path, "id"));
    if (table.id.empty()) r.fail(child(path, "id"), "empty id");
  }
  table.constant = mln_constant_for_id(table.id);
}

/// What of the sensor a scene has, for reading the objects' observations.
struct SensorInfo {
  std::vector<std::string> camera_ids;  ///< of `cameras` (empty for a version-1 `camera`)
  bool has_camera = false;
  bool has_depth = false;
  bool v2_allowed = true;  ///< false when the file says version 1
};

Eigen::Vector2d read_pixel(const JsonReader& r, const json& v, const std::string& path) {
  const auto uv = r.numbers(v, path, 2);
  for (std::size_t j = 0; j < 2; ++j)
    (void)r.in_range(v[j], element(path, j), -detail::kMaxPixels, detail::kMaxPixels, "px");
  return {uv[0], uv[1]};
}

void v2_only(const JsonReader& r, const SensorInfo& sensor, const std::string& path) {
  if (!sensor.v2_allowed)
    r.fail(path, "a version-2 member in a file that says \"version\": 1 (write 2)");
}

Keypoints read_keypoints(const JsonReader& r, const json& v, const std::string& path,
                         const SensorInfo& sensor) {
  r.expect_object(v, path, {"model", "image", "views", "depth_m"});
  const json& model = r.required(v, path, "model");
  const std::string mp = child(path, "model");
  if (!model.is_array()) r.fail(mp, "expected an array of [x, y, z] points");
  Keypoints kp;
  for (std::size_t i = 0; i < model.size(); ++i)
    kp.model.push_back(r.point(model[i], element(mp, i)));
  const std::size_t n = kp.model.size();
  const json* image = JsonReader::optional(v, "image");
  const json* views = JsonReader::optional(v, "views");
  const json* depth = JsonReader::optional(v, "depth_m");
  if (image != nullptr && views != nullptr)
    r.fail(child(path, "views"), "a keypoints object has `image` or `views`, not both");
  if (image == nullptr && views == nullptr && depth == nullptr)
    r.fail(child(path, "image"), "missing (or `views` / `depth_m`)");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n_cameras = std::max<std::size_t>(1, sensor.camera_ids.size());
  kp.image.assign(n, Eigen::Vector2d(nan, nan));
  if (image != nullptr) {
    const std::string ip = child(path, "image");
    if (!image->is_array()) r.fail(ip, "expected an array of [u, v] pixel positions");
    if (image->size() != n)
      r.fail(path, fmt::format("model has {} points but image has {}: they must be matched one to "
                               "one",
                               n, image->size()));
    for (std::size_t i = 0; i < n; ++i) kp.image[i] = read_pixel(r, (*image)[i], element(ip, i));
  }
  if (n_cameras > 1 || views != nullptr)
    kp.other_views.assign(n_cameras - 1, std::vector<Eigen::Vector2d>(n, {nan, nan}));
  if (views != nullptr) {
    const std::string vp = child(path, "views");
    v2_only(r, sensor, vp);
    if (sensor.camera_ids.empty())
      r.fail(vp, "views need a `cameras` rig (the scene has a version-1 `camera`: use `image`)");
    if (!views->is_object())
      r.fail(vp, fmt::format("expected an object {{camera id: [[u, v] or null, ...]}}, got {}",
                             detail::json_type_name(*views)));
    for (const auto& [id, list] : views->items()) {
      const std::string cp = child(vp, id.c_str());
      const auto it = std::find(sensor.camera_ids.begin(), sensor.camera_ids.end(), id);
      if (it == sensor.camera_ids.end())
        r.fail(cp, fmt::format("unknown camera id \"{}\" (cameras: {})", id,
                               fmt::join(sensor.camera_ids, ", ")));
      const auto c = static_cast<std::size_t>(it - sensor.camera_ids.begin());
      if (!list.is_array())
        r.fail(cp, fmt::format("expected an array of [u, v] or null, got {}",
                               detail::json_type_name(list)));
      if (list.size() != n)
        r.fail(cp, fmt::format("expected {} entries (one per model point, null where unseen), "
                               "got {}",
                               n, list.size()));
      auto& out = c == 0 ? kp.image : kp.other_views[c - 1];
      for (std::size_t i = 0; i < n; ++i)
        if (!list[i].is_null()) out[i] = read_pixel(r, list[i], element(cp, i));
    }
  }
  if (depth != nullptr) {
    const std::string dp = child(path, "depth_m");
    v2_only(r, sensor, dp);
    if (!sensor.has_depth)
      r.fail(dp, "measured depths but the scene has no `depth` section (its camera and noise)");
    if (!depth->is_array()) r.fail(dp, "expected an array of depths (m) or null");
    if (depth->size() != n)
      r.fail(dp, fmt::format("expected {} entries (one per model point, null where none), got {}",
                             n, depth->size()));
    kp.depth_m.assign(n, nan);
    for (std::size_t i = 0; i < n; ++i)
      if (!(*depth)[i].is_null()) {
        (void)r.positive((*depth)[i], element(dp, i));
        kp.depth_m[i] = r.in_range((*depth)[i], element(dp, i), 1e-6, detail::kMaxCoordinateM, "m");
      }
  }
  return kp;
}

std::optional<double> read_score(const JsonReader& r, const json& v, const std::string& path) {
  return r.in_range(v, path, 0.0, 1.0, "(score)");
}

SceneObject read_object(const JsonReader& r, const json& v, const std::string& path,
                        bool& uses_sensor_frame, const SensorInfo& sensor) {
  r.expect_object(v, path,
                  {"id", "class", "half_extents", "frame", "pose", "proposal_sigma", "keypoints",
                   "score", "hypotheses", "extra"});
  SceneObject o;
  o.id = r.string(r.required(v, path, "id"), child(path, "id"));
  if (o.id.empty()) r.fail(child(path, "id"), "empty id");
  o.constant = mln_constant_for_id(o.id);
  if (const json* c = JsonReader::optional(v, "class")) o.cls = r.string(*c, child(path, "class"));
  o.half_extents =
      r.positive_vec3(r.required(v, path, "half_extents"), child(path, "half_extents"));
  std::string frame = "sensor";
  if (const json* f = JsonReader::optional(v, "frame")) frame = r.string(*f, child(path, "frame"));
  if (frame != "sensor" && frame != "table")
    r.fail(child(path, "frame"),
           fmt::format("unknown frame \"{}\" (expected sensor or table)", frame));
  uses_sensor_frame = frame == "sensor";
  o.pose_table = r.pose(r.required(v, path, "pose"), child(path, "pose"));
  if (const json* s = JsonReader::optional(v, "proposal_sigma")) {
    const std::string sp = child(path, "proposal_sigma");
    r.expect_object(*s, sp, {"rot_rad", "trans_m"});
    if (const json* x = JsonReader::optional(*s, "rot_rad")) {
      (void)r.positive(*x, child(sp, "rot_rad"));
      o.proposal.rot_rad = r.in_range(*x, child(sp, "rot_rad"), 1e-9, 3.2, "rad");
    }
    if (const json* x = JsonReader::optional(*s, "trans_m")) {
      (void)r.positive(*x, child(sp, "trans_m"));
      o.proposal.trans_m = r.in_range(*x, child(sp, "trans_m"), 1e-9, detail::kMaxCoordinateM, "m");
    }
  }
  if (const json* k = JsonReader::optional(v, "keypoints"))
    o.keypoints = read_keypoints(r, *k, child(path, "keypoints"), sensor);
  if (const json* sc = JsonReader::optional(v, "score")) {
    v2_only(r, sensor, child(path, "score"));
    o.score = read_score(r, *sc, child(path, "score"));
  }
  if (const json* h = JsonReader::optional(v, "hypotheses")) {
    const std::string hp = child(path, "hypotheses");
    v2_only(r, sensor, hp);
    if (!h->is_array()) r.fail(hp, "expected an array of {\"pose\": ..., \"score\": ...}");
    for (std::size_t k = 0; k < h->size(); ++k) {
      const std::string ep = element(hp, k);
      r.expect_object((*h)[k], ep, {"pose", "score"});
      PoseHypothesis hyp;
      hyp.pose_table = r.pose(r.required((*h)[k], ep, "pose"), child(ep, "pose"));
      if (const json* sc = JsonReader::optional((*h)[k], "score"))
        hyp.score = read_score(r, *sc, child(ep, "score"));
      o.hypotheses.push_back(hyp);
    }
  }
  if (const json* e = JsonReader::optional(v, "extra")) {
    v2_only(r, sensor, child(path, "extra"));
    o.extra_json = e->dump();
  }
  return o;
}

void read_rig(const JsonReader& r, const json& v, Scene& scene, SensorInfo& rig) {
  v2_only(r, rig, "cameras");
  scene.version = 2;
  if (!v.is_array() || v.empty()) r.fail("cameras", "expected a non-empty array of cameras");
  for (std::size_t c = 0; c < v.size(); ++c) {
    const std::string path = element("cameras", c);
    Camera cam;
    read_camera(r, v[c], cam, path, /*in_rig=*/true);
    if (std::find(rig.camera_ids.begin(), rig.camera_ids.end(), cam.id) != rig.camera_ids.end())
      r.fail(child(path, "id"), fmt::format("duplicate camera id \"{}\"", cam.id));
    if (c == 0) {
      const Pose& T = cam.T_sensor_camera;
      const double dev = std::max((T.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                                  T.translation().cwiseAbs().maxCoeff());
      if (dev > 1e-9)
        r.fail(child(path, "T_sensor_camera"),
               "must be the identity for cameras[0] (its frame is the sensor frame)");
    }
    rig.camera_ids.push_back(cam.id);
    if (c == 0)
      scene.camera = std::move(cam);
    else
      scene.other_cameras.push_back(std::move(cam));
  }
}

void read_depth(const JsonReader& r, const json& v, Scene& scene, const SensorInfo& rig) {
  const std::string path = "depth";
  v2_only(r, rig, path);
  scene.version = 2;
  r.expect_object(v, path, {"camera", "sigma_m"});
  if (!scene.has_camera) r.fail(path, "a depth section needs a camera (`cameras`)");
  DepthSensor d;
  if (const json* c = JsonReader::optional(v, "camera")) {
    const std::string id = r.string(*c, child(path, "camera"));
    const auto it = std::find(rig.camera_ids.begin(), rig.camera_ids.end(), id);
    if (it == rig.camera_ids.end())
      r.fail(child(path, "camera"),
             rig.camera_ids.empty()
                 ? fmt::format("camera id \"{}\" but the scene has no `cameras` rig", id)
                 : fmt::format("unknown camera id \"{}\" (cameras: {})", id,
                               fmt::join(rig.camera_ids, ", ")));
    d.camera = static_cast<std::size_t>(it - rig.camera_ids.begin());
  }
  const std::string sp = child(path, "sigma_m");
  const json& s = r.required(v, path, "sigma_m");
  r.expect_object(s, sp, {"c0", "c2"});
  d.c0 = r.in_range(r.required(s, sp, "c0"), child(sp, "c0"), 0.0, 1.0, "m");
  d.c2 = r.in_range(r.required(s, sp, "c2"), child(sp, "c2"), 0.0, 1.0, "1/m");
  if (!(d.c0 + d.c2 > 0)) r.fail(sp, "c0 and c2 are both 0: a depth needs a positive sigma");
  scene.depth = d;
}

/// An object whose centre is at or behind a camera that sees one of its keypoints (or the depth
/// camera, when it has depths) is an error: no projection can explain the observation.
void check_in_front(const JsonReader& r, const Scene& scene, const SceneObject& o,
                    const std::string& path) {
  if (!scene.has_camera) return;
  const Eigen::Vector3d centre = scene.table.T_sensor_table * o.pose_table.translation();
  for (std::size_t c = 0; c < scene.num_cameras(); ++c) {
    bool seen = false;
    for (const auto& p : o.keypoints.view(c)) seen = seen || std::isfinite(p.x());
    if (scene.depth && scene.depth->camera == c)
      for (double d : o.keypoints.depth_m) seen = seen || std::isfinite(d);
    if (!seen) continue;
    const Camera& cam = scene.camera_at(c);
    const double z = (cam.T_sensor_camera.inverse() * centre).z();
    if (!(z > 0))
      r.fail(child(path, "pose"),
             fmt::format("the object is behind camera {} (its centre at z = {:.4g} m in that "
                         "camera's frame) but the camera sees its keypoints",
                         cam.id.empty() ? std::string("camera") : "\"" + cam.id + "\"", z));
  }
}

std::vector<std::string> read_ids(const JsonReader& r, const json& v, const std::string& path,
                                  const std::map<std::string, std::size_t>& known) {
  if (!v.is_array()) r.fail(path, "expected an array of ids");
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::string id = r.string(v[i], element(path, i));
    if (!known.count(id)) r.fail(element(path, i), fmt::format("unknown id \"{}\"", id));
    ids.push_back(std::move(id));
  }
  return ids;
}

GroundTruth read_ground_truth(const JsonReader& r, const json& v,
                              const std::map<std::string, std::size_t>& known, bool looser) {
  const std::string path = "ground_truth";
  GroundTruth gt;
  if (looser) {
    // Version 2: other members are kept (and ignored outside scene eval); no `support` means
    // "support not labelled".
    if (!v.is_object())
      r.fail(path, fmt::format("expected an object, got {}", detail::json_type_name(v)));
    for (const auto& [key, value] : v.items())
      if (key != "false" && key != "hidden" && key != "support")
        gt.other_members.emplace_back(key, value.dump());
    gt.support_labelled = JsonReader::optional(v, "support") != nullptr;
  } else {
    r.expect_object(v, path, {"false", "hidden", "support"});
  }
  if (const json* f = JsonReader::optional(v, "false"))
    gt.false_ids = read_ids(r, *f, child(path, "false"), known);
  if (const json* h = JsonReader::optional(v, "hidden"))
    gt.hidden_ids = read_ids(r, *h, child(path, "hidden"), known);
  if (const json* s = JsonReader::optional(v, "support")) {
    const std::string sp = child(path, "support");
    if (!s->is_array()) r.fail(sp, "expected an array of [supporter, supported] pairs");
    for (std::size_t i = 0; i < s->size(); ++i) {
      const auto pair = read_ids(r, (*s)[i], element(sp, i), known);
      if (pair.size() != 2)
        r.fail(element(sp, i), fmt::format("expected 2 ids, got {}", pair.size()));
      gt.support.emplace_back(pair[0], pair[1]);
    }
  }
  return gt;
}

}  // namespace

Scene load_scene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot read the file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  Scene scene = parse_scene(buffer.str(), path);
  return scene;
}

Scene parse_scene(const std::string& json_text, const std::string& name) {
  const json root = detail::parse_json(json_text, name);
  const JsonReader r(name);
  r.expect_object(root, "",
                  {"format", "version", "units", "camera", "cameras", "depth", "table", "objects",
                   "ground_truth", "provenance", "extra"});
  if (const json* f = JsonReader::optional(root, "format")) {
    if (r.string(*f, "format") != "ksmc-scene")
      r.fail("format", fmt::format("expected \"ksmc-scene\", got \"{}\"", f->get<std::string>()));
  }
  long long declared_version = 0;  // 0: not given
  if (const json* v = JsonReader::optional(root, "version")) {
    if (!v->is_number_integer() || (v->get<long long>() != 1 && v->get<long long>() != 2))
      r.fail("version", "unsupported version (this ksmc reads versions 1 and 2)");
    declared_version = v->get<long long>();
  }
  if (const json* u = JsonReader::optional(root, "units")) {
    if (r.string(*u, "units") != "m")
      r.fail("units",
             fmt::format("units \"{}\" not supported yet (only \"m\")", u->get<std::string>()));
  }
  Scene scene;
  scene.path = name;
  SensorInfo rig;
  rig.v2_allowed = declared_version != 1;
  if (declared_version == 2) scene.version = 2;
  const json* cameras = JsonReader::optional(root, "cameras");
  if (const json* c = JsonReader::optional(root, "camera")) {
    if (cameras != nullptr) r.fail("cameras", "a scene has `camera` or `cameras`, not both");
    read_camera(r, *c, scene.camera);
  } else if (cameras != nullptr) {
    read_rig(r, *cameras, scene, rig);
  } else {
    scene.has_camera = false;
  }
  rig.has_camera = scene.has_camera;
  if (const json* d = JsonReader::optional(root, "depth")) {
    read_depth(r, *d, scene, rig);
    rig.has_depth = true;
  }
  if (const json* e = JsonReader::optional(root, "extra")) {
    v2_only(r, rig, "extra");
    scene.extra_json = e->dump();
    scene.version = 2;
  }
  bool has_transform = false;
  if (const json* t = JsonReader::optional(root, "table"))
    read_table(r, *t, scene.table, has_transform);

  const json& objects = r.required(root, "", "objects");
  if (!objects.is_array()) r.fail("objects", "expected an array of objects");
  // Every body's constant, to reject duplicate ids and constants that collide after mapping.
  std::map<std::string, std::size_t> ids{{scene.table.id, 0}};
  std::map<std::string, std::string> constants{{scene.table.constant, "table.id"}};
  const Pose table_from_sensor = scene.table.T_sensor_table.inverse();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string path = element("objects", i);
    bool sensor = false;
    SceneObject o = read_object(r, objects[i], path, sensor, rig);
    const std::string id_path = child(path, "id");
    if (ids.count(o.id)) {
      const std::size_t j = ids[o.id];
      r.fail(id_path, j == 0 ? fmt::format("id \"{}\" is the table's id", o.id)
                             : fmt::format("duplicate id \"{}\" (also objects[{}])", o.id, j - 1));
    }
    if (constants.count(o.constant))
      r.fail(id_path, fmt::format("id \"{}\" maps to the MLN constant {}, as does {}: rename one",
                                  o.id, o.constant, constants[o.constant]));
    if (sensor && !has_transform)
      r.fail(child(path, "frame"),
             "pose in the sensor frame but the scene has no table.T_sensor_table");
    if (!o.keypoints.model.empty() && !scene.has_camera)
      r.fail(child(path, "keypoints"), "keypoints need a camera (no \"camera\" in the scene)");
    if (sensor) {
      for (PoseHypothesis& h : o.hypotheses) h.pose_table = table_from_sensor * h.pose_table;
      o.pose_table = table_from_sensor * o.pose_table;
      // Within range in the sensor frame, but the table frame is where evidence is computed.
      if (o.pose_table.translation().cwiseAbs().maxCoeff() > detail::kMaxCoordinateM)
        r.fail(child(path, "pose"),
               fmt::format("in the table frame the position is out of range (|t| <= {:g} m per "
                           "axis)",
                           detail::kMaxCoordinateM));
    }
    check_in_front(r, scene, o, path);
    if (o.score || !o.hypotheses.empty() || !o.extra_json.empty() || !o.keypoints.depth_m.empty() ||
        !o.keypoints.other_views.empty())
      scene.version = 2;
    ids[o.id] = i + 1;
    constants[o.constant] = id_path;
    scene.objects.push_back(std::move(o));
  }
  if (const json* gt = JsonReader::optional(root, "ground_truth")) {
    scene.ground_truth = read_ground_truth(r, *gt, ids, declared_version == 2);
    for (const auto& [key, value] : scene.ground_truth->other_members)
      scene.warnings.push_back(fmt::format(
          "ground_truth.{}: not a member ksmc reads (false, hidden, support): ignored", key));
  }
  if (scene.objects.empty()) {
    scene.warnings.push_back("the scene has no objects");
  } else {
    std::size_t observations = 0;
    for (const SceneObject& o : scene.objects) observations += o.keypoints.num_observations();
    if (observations == 0 && scene.has_camera)
      scene.warnings.push_back(
          "no object has an observation (keypoint or depth): the likelihood is the pose prior "
          "around the estimates alone");
  }
  if (const json* p = JsonReader::optional(root, "provenance")) scene.provenance_json = p->dump();
  return scene;
}

namespace {

json pose_json(const Pose& p) {
  json r = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.push_back(p.linear()(i, j));
  return {{"R", r}, {"t", {p.translation().x(), p.translation().y(), p.translation().z()}}};
}

json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

bool needs_version_2(const Scene& scene) {
  if (scene.version == 2 || !scene.other_cameras.empty() || scene.depth ||
      !scene.extra_json.empty())
    return true;
  for (const SceneObject& o : scene.objects) {
    if (o.score || !o.hypotheses.empty() || !o.extra_json.empty() || !o.keypoints.depth_m.empty())
      return true;
    for (const auto& p : o.keypoints.image)
      if (!std::isfinite(p.x())) return true;
  }
  return scene.ground_truth &&
         (!scene.ground_truth->support_labelled || !scene.ground_truth->other_members.empty());
}

std::string camera_id(const Scene& scene, std::size_t c) {
  const std::string& id = scene.camera_at(c).id;
  return id.empty() ? fmt::format("camera{}", c) : id;
}

json camera_json(const Camera& c) {
  json k = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k.push_back(c.K(i, j));
  json cam = {{"width", c.width},
              {"height", c.height},
              {"K", k},
              {"dist", c.dist},
              {"keypoint_sigma_px", {c.sigma_x_px, c.sigma_y_px}}};
  if (!c.image.empty()) cam["image"] = c.image;
  return cam;
}

json pixels_json(const std::vector<Eigen::Vector2d>& pixels) {
  json out = json::array();
  for (const auto& p : pixels)
    out.push_back(std::isfinite(p.x()) ? json{p.x(), p.y()} : json(nullptr));
  return out;
}

json keypoints_json(const Scene& scene, const Keypoints& kp, bool v2) {
  json model = json::array();
  for (const auto& m : kp.model) model.push_back(vec_json(m));
  json out = {{"model", model}};
  if (!v2) {
    out["image"] = pixels_json(kp.image);
    return out;
  }
  json views = json::object();
  for (std::size_t c = 0; c < scene.num_cameras(); ++c) {
    if (c > 0 && c - 1 >= kp.other_views.size()) break;
    const auto& view = kp.view(c);
    bool any = false;
    for (const auto& p : view) any = any || std::isfinite(p.x());
    if (any) views[camera_id(scene, c)] = pixels_json(view);
  }
  if (!views.empty()) out["views"] = views;
  if (!kp.depth_m.empty()) {
    json d = json::array();
    for (double z : kp.depth_m) d.push_back(std::isfinite(z) ? json(z) : json(nullptr));
    out["depth_m"] = d;
  }
  return out;
}

}  // namespace

std::string scene_to_json(const Scene& scene) {
  const bool v2 = needs_version_2(scene);
  json root;
  root["format"] = "ksmc-scene";
  root["version"] = v2 ? 2 : 1;
  root["units"] = "m";
  if (scene.has_camera && !v2) root["camera"] = camera_json(scene.camera);
  if (scene.has_camera && v2) {
    json cams = json::array();
    for (std::size_t c = 0; c < scene.num_cameras(); ++c) {
      json cam = camera_json(scene.camera_at(c));
      cam["id"] = camera_id(scene, c);
      if (c > 0) cam["T_sensor_camera"] = pose_json(scene.camera_at(c).T_sensor_camera);
      cams.push_back(std::move(cam));
    }
    root["cameras"] = cams;
  }
  if (scene.depth)
    root["depth"] = {{"camera", camera_id(scene, scene.depth->camera)},
                     {"sigma_m", {{"c0", scene.depth->c0}, {"c2", scene.depth->c2}}}};
  root["table"] = {{"T_sensor_table", pose_json(scene.table.T_sensor_table)},
                   {"half_extents", vec_json(scene.table.half_extents)},
                   {"id", scene.table.id}};
  json objects = json::array();
  for (const SceneObject& o : scene.objects) {
    json obj = {
        {"id", o.id},
        {"half_extents", vec_json(o.half_extents)},
        {"frame", "table"},
        {"pose", pose_json(o.pose_table)},
        {"proposal_sigma", {{"rot_rad", o.proposal.rot_rad}, {"trans_m", o.proposal.trans_m}}}};
    if (!o.cls.empty()) obj["class"] = o.cls;
    if (!o.keypoints.model.empty()) obj["keypoints"] = keypoints_json(scene, o.keypoints, v2);
    if (o.score) obj["score"] = *o.score;
    if (!o.hypotheses.empty()) {
      json hyps = json::array();
      for (const PoseHypothesis& h : o.hypotheses) {
        json hj = {{"pose", pose_json(h.pose_table)}};
        if (h.score) hj["score"] = *h.score;
        hyps.push_back(std::move(hj));
      }
      obj["hypotheses"] = hyps;
    }
    if (!o.extra_json.empty()) obj["extra"] = json::parse(o.extra_json);
    objects.push_back(std::move(obj));
  }
  root["objects"] = objects;
  if (scene.ground_truth) {
    const GroundTruth& g = *scene.ground_truth;
    json support = json::array();
    for (const auto& [a, b] : g.support) support.push_back({a, b});
    json gt = {{"false", g.false_ids}, {"hidden", g.hidden_ids}};
    if (g.support_labelled) gt["support"] = support;
    for (const auto& [key, value] : g.other_members) gt[key] = json::parse(value);
    root["ground_truth"] = gt;
  }
  if (!scene.provenance_json.empty()) root["provenance"] = json::parse(scene.provenance_json);
  if (!scene.extra_json.empty()) root["extra"] = json::parse(scene.extra_json);
  return root.dump(2) + "\n";
}

}  // namespace ksmc::scene
