// The provenance of a synthetic scene (scene/datasets/synth.hpp): enough to regenerate it (options,
// seed, index) and to explain an evaluation (roles, true poses, removed supporters).
#include <nlohmann/json.hpp>

#include "scene/datasets/synth.hpp"

namespace ksmc::scene {
namespace {

using nlohmann::json;

constexpr const char* kGenerator = "ksmc scene synth";

json pose_json(const Pose& p) {
  json r = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.push_back(p.linear()(i, j));
  const Eigen::Vector3d t = p.translation();
  return {{"R", r}, {"t", {t.x(), t.y(), t.z()}}};
}

// Every option, by name: one list for writing and reading.
template <class F>
void for_each_option(SynthOptions& o, F&& f) {
  f("min_base", o.min_base);
  f("max_base", o.max_base);
  f("stack_probability", o.stack_probability);
  f("stack3_probability", o.stack3_probability);
  f("lean_probability", o.lean_probability);
  f("hidden_probability", o.hidden_probability);
  f("false_probability", o.false_probability);
  f("false_on_table_probability", o.false_on_table_probability);
  f("tower_probability", o.tower_probability);
  f("touch_probability", o.touch_probability);
  f("aframe_probability", o.aframe_probability);
  f("prop_probability", o.prop_probability);
  f("hidden_under_stack", o.hidden_under_stack);
  f("min_objects", o.min_objects);
  f("max_objects", o.max_objects);
  f("keypoints_per_object", o.keypoints_per_object);
  f("pose_noise_deg", o.pose_noise_deg);
  f("pose_noise_mm", o.pose_noise_mm);
  f("keypoint_noise_px", o.keypoint_noise_px);
  f("outlier_fraction", o.outlier_fraction);
  f("outlier_min_px", o.outlier_min_px);
  f("outlier_max_px", o.outlier_max_px);
  f("keypoints_per_face", o.keypoints_per_face);
  f("image_width", o.image_width);
  f("image_height", o.image_height);
  f("focal_px", o.focal_px);
  f("min_keypoints", o.min_keypoints);
  f("keypoint_sigma_px", o.keypoint_sigma_px);
  f("proposal_rot_rad", o.proposal_rot_rad);
  f("proposal_trans_m", o.proposal_trans_m);
  f("max_attempts", o.max_attempts);
  f("evidence_contact_distance_m", o.evidence.contact_distance_m);
  f("evidence_intersect_depth_m", o.evidence.intersect_depth_m);
  f("evidence_vertical_angle_rad", o.evidence.vertical_angle_rad);
  f("evidence_higher_margin_m", o.evidence.higher_margin_m);
}

}  // namespace

std::string synth_provenance_json(const SynthScene& sc, const SynthOptions& options,
                                  std::uint64_t seed, std::size_t index) {
  json opts = json::object();
  SynthOptions o = options;
  for_each_option(o, [&](const char* name, auto& v) { opts[name] = v; });
  opts["sensor"] = synth_sensor_name(options.sensor);
  opts["baseline_m"] = options.baseline_m;
  opts["depth_c0"] = options.depth_c0;
  opts["depth_c2"] = options.depth_c2;
  opts["evidence_higher_rule"] =
      options.evidence.higher_rule == HigherRule::Centre ? "centre" : "centre-above-top";
  json objects = json::array();
  for (std::size_t i = 0; i < sc.scene.objects.size(); ++i)
    objects.push_back({{"id", sc.scene.objects[i].id},
                       {"role", synth_role_name(sc.roles[i])},
                       {"rests_on", sc.rests_on[i]},
                       {"true_pose", pose_json(sc.true_poses[i])}});
  json removed = json::array();
  for (const auto& r : sc.removed) {
    const Eigen::Vector3d h = r.half_extents;
    removed.push_back({{"half_extents", {h.x(), h.y(), h.z()}}, {"pose", pose_json(r.pose_table)}});
  }
  json root = {{"generator", kGenerator}, {"seed", seed},    {"index", index},
               {"attempts", sc.attempts}, {"options", opts}, {"objects", objects},
               {"removed", removed}};
  return root.dump();
}

SynthOrigin synth_origin(const std::string& provenance_json) {
  SynthOrigin origin;
  try {
    const json root = json::parse(provenance_json);
    if (!root.is_object() || root.value("generator", std::string()) != kGenerator)
      throw SynthError("provenance.generator is not '" + std::string(kGenerator) +
                       "' (not a scene written by ksmc scene synth)");
    origin.seed = root.at("seed").get<std::uint64_t>();
    origin.index = root.at("index").get<std::size_t>();
    const json& opts = root.at("options");
    // Options added after a set was written keep their defaults (which draw nothing).
    for_each_option(origin.options, [&](const char* name, auto& v) {
      if (opts.contains(name)) v = opts.at(name).get<std::remove_reference_t<decltype(v)>>();
    });
    // The sensor options came later: older provenances are mono.
    const std::string sensor = opts.value("sensor", std::string("mono"));
    if (sensor == "stereo")
      origin.options.sensor = SynthSensor::Stereo;
    else if (sensor == "rgbd")
      origin.options.sensor = SynthSensor::Rgbd;
    else if (sensor != "mono")
      throw SynthError("provenance.options.sensor: unknown sensor '" + sensor + "'");
    origin.options.baseline_m = opts.value("baseline_m", origin.options.baseline_m);
    origin.options.depth_c0 = opts.value("depth_c0", origin.options.depth_c0);
    origin.options.depth_c2 = opts.value("depth_c2", origin.options.depth_c2);
    const std::string rule = opts.at("evidence_higher_rule").get<std::string>();
    origin.options.evidence.higher_rule =
        rule == "centre" ? HigherRule::Centre : HigherRule::CentreAboveTop;
  } catch (const json::exception& e) {
    throw SynthError(std::string("provenance: ") + e.what());
  }
  if (auto e = origin.options.validate(); !e.empty()) throw SynthError("provenance.options." + e);
  return origin;
}

}  // namespace ksmc::scene
