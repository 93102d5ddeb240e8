#include "scene/model/io.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "scene/model/constant_name.hpp"
#include "scene/model/json_read.hpp"

namespace ksmc::scene {
namespace {

using detail::child;
using detail::element;
using detail::json;
using detail::JsonReader;

void read_camera(const JsonReader& r, const json& v, Camera& cam) {
  const std::string path = "camera";
  r.expect_object(v, path, {"width", "height", "K", "dist", "keypoint_sigma_px", "image"});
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

Keypoints read_keypoints(const JsonReader& r, const json& v, const std::string& path) {
  r.expect_object(v, path, {"model", "image"});
  const json& model = r.required(v, path, "model");
  const json& image = r.required(v, path, "image");
  const std::string mp = child(path, "model"), ip = child(path, "image");
  if (!model.is_array()) r.fail(mp, "expected an array of [x, y, z] points");
  if (!image.is_array()) r.fail(ip, "expected an array of [u, v] pixel positions");
  if (model.size() != image.size())
    r.fail(path, fmt::format("model has {} points but image has {}: they must be matched one to "
                             "one",
                             model.size(), image.size()));
  Keypoints kp;
  for (std::size_t i = 0; i < model.size(); ++i) {
    kp.model.push_back(r.point(model[i], element(mp, i)));
    const auto uv = r.numbers(image[i], element(ip, i), 2);
    for (std::size_t j = 0; j < 2; ++j)
      (void)r.in_range(image[i][j], element(element(ip, i), j), -detail::kMaxPixels,
                       detail::kMaxPixels, "px");
    kp.image.emplace_back(uv[0], uv[1]);
  }
  return kp;
}

SceneObject read_object(const JsonReader& r, const json& v, const std::string& path,
                        bool& uses_sensor_frame) {
  r.expect_object(v, path,
                  {"id", "class", "half_extents", "frame", "pose", "proposal_sigma", "keypoints"});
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
    o.keypoints = read_keypoints(r, *k, child(path, "keypoints"));
  return o;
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
                              const std::map<std::string, std::size_t>& known) {
  const std::string path = "ground_truth";
  r.expect_object(v, path, {"false", "hidden", "support"});
  GroundTruth gt;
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
  r.expect_object(
      root, "",
      {"format", "version", "units", "camera", "table", "objects", "ground_truth", "provenance"});
  if (const json* f = JsonReader::optional(root, "format")) {
    if (r.string(*f, "format") != "ksmc-scene")
      r.fail("format", fmt::format("expected \"ksmc-scene\", got \"{}\"", f->get<std::string>()));
  }
  if (const json* v = JsonReader::optional(root, "version")) {
    if (!v->is_number_integer() || v->get<long long>() != 1)
      r.fail("version", "unsupported version (this ksmc reads version 1)");
  }
  if (const json* u = JsonReader::optional(root, "units")) {
    if (r.string(*u, "units") != "m")
      r.fail("units",
             fmt::format("units \"{}\" not supported yet (only \"m\")", u->get<std::string>()));
  }
  Scene scene;
  scene.path = name;
  if (const json* c = JsonReader::optional(root, "camera"))
    read_camera(r, *c, scene.camera);
  else
    scene.has_camera = false;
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
    SceneObject o = read_object(r, objects[i], path, sensor);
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
      o.pose_table = table_from_sensor * o.pose_table;
      // Within range in the sensor frame, but the table frame is where evidence is computed.
      if (o.pose_table.translation().cwiseAbs().maxCoeff() > detail::kMaxCoordinateM)
        r.fail(child(path, "pose"),
               fmt::format("in the table frame the position is out of range (|t| <= {:g} m per "
                           "axis)",
                           detail::kMaxCoordinateM));
    }
    ids[o.id] = i + 1;
    constants[o.constant] = id_path;
    scene.objects.push_back(std::move(o));
  }
  if (const json* gt = JsonReader::optional(root, "ground_truth"))
    scene.ground_truth = read_ground_truth(r, *gt, ids);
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

}  // namespace

std::string scene_to_json(const Scene& scene) {
  json root;
  root["format"] = "ksmc-scene";
  root["version"] = 1;
  root["units"] = "m";
  if (scene.has_camera) {
    const Camera& c = scene.camera;
    json k = json::array();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) k.push_back(c.K(i, j));
    json cam = {{"width", c.width},
                {"height", c.height},
                {"K", k},
                {"dist", c.dist},
                {"keypoint_sigma_px", {c.sigma_x_px, c.sigma_y_px}}};
    if (!c.image.empty()) cam["image"] = c.image;
    root["camera"] = cam;
  }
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
    if (!o.keypoints.model.empty()) {
      json model = json::array(), image = json::array();
      for (const auto& m : o.keypoints.model) model.push_back(vec_json(m));
      for (const auto& p : o.keypoints.image) image.push_back({p.x(), p.y()});
      obj["keypoints"] = {{"model", model}, {"image", image}};
    }
    objects.push_back(std::move(obj));
  }
  root["objects"] = objects;
  if (scene.ground_truth) {
    json support = json::array();
    for (const auto& [a, b] : scene.ground_truth->support) support.push_back({a, b});
    root["ground_truth"] = {{"false", scene.ground_truth->false_ids},
                            {"hidden", scene.ground_truth->hidden_ids},
                            {"support", support}};
  }
  if (!scene.provenance_json.empty()) root["provenance"] = json::parse(scene.provenance_json);
  return root.dump(2) + "\n";
}

}  // namespace ksmc::scene
