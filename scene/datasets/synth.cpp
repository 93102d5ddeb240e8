// The scene generator (scene/datasets/synth.hpp): random layouts, checked against the evidence of
// their true poses, observed with keypoints, pose noise and outliers; labels and provenance.
#include "scene/datasets/synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "scene/datasets/synth_layout.hpp"

namespace ksmc::scene {
namespace {

using detail::Layout;
using detail::LayoutBody;

// Stream numbers of synth_scene (SynthRng::stream).
enum Stream : std::uint64_t {
  kLayout = 1,
  kKeypoints,
  kPixelNoise,
  kPoseNoise,
  kOutliers,
  kOrder,
  kSubset,
  kRigNoise,     // other views and depths (issue #13)
  kRigOutliers,  // their outliers
};

/// Keeps `n` of the keypoints, chosen by a partial random permutation, in their original order.
void keep_random_subset(Keypoints& k, std::size_t n, SynthRng& rng) {
  const std::size_t m = k.model.size();
  if (m <= n) return;
  std::vector<std::size_t> idx(m);
  for (std::size_t i = 0; i < m; ++i) idx[i] = i;
  for (std::size_t i = 0; i < n; ++i) std::swap(idx[i], idx[i + rng.next() % (m - i)]);
  idx.resize(n);
  std::sort(idx.begin(), idx.end());
  Keypoints out;
  for (const std::size_t i : idx) {
    out.model.push_back(k.model[i]);
    out.image.push_back(k.image[i]);
  }
  k = std::move(out);
}

std::string prob_error(const char* name, double p) {
  if (!(p >= 0.0 && p <= 1.0))
    return fmt::format("{}: expected a probability in [0, 1], got {}", name, p);
  return {};
}

Camera synth_camera(const SynthOptions& o) {
  Camera c;
  c.width = o.image_width;
  c.height = o.image_height;
  const double cx = (o.image_width - 1) / 2.0, cy = (o.image_height - 1) / 2.0;
  c.K << o.focal_px, 0.0, cx, 0.0, o.focal_px, cy, 0.0, 0.0, 1.0;
  c.dist = {0, 0, 0, 0, 0};
  c.sigma_x_px = c.sigma_y_px = o.keypoint_sigma_px;
  return c;
}

/// The observed bodies (not removed) in the order they get their ids.
std::vector<int> observed_order(const Layout& L, SynthRng& rng) {
  std::vector<int> order;
  for (std::size_t i = 0; i < L.bodies.size(); ++i)
    if (!L.bodies[i].removed) order.push_back(static_cast<int>(i));
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);
  return order;
}

using PairSet = std::set<std::pair<std::size_t, std::size_t>>;  // body indices, a < b or ordered

/// Compares the evidence of the true observed poses with the labels of the layout; returns the
/// first mismatch, or empty. `scene_body[i]` is the evidence body of layout body i (0 = none).
std::string check_labels(const Layout& L, const std::vector<std::size_t>& scene_body,
                         const SceneEvidence& ev, bool hidden_under_stack, PairSet& support) {
  auto body_of = [&](int layout_index) {
    return layout_index < 0 ? std::size_t{0} : scene_body[layout_index];
  };
  PairSet contact, intersect;
  support.clear();
  std::vector<std::uint8_t> stable(ev.num_bodies, 0), hover(ev.num_bodies, 0);
  stable[0] = 1;
  for (std::size_t i = 0; i < L.bodies.size(); ++i) {
    const LayoutBody& b = L.bodies[i];
    const std::size_t me = scene_body[i];
    if (me == 0) continue;  // removed
    const std::size_t on = body_of(b.rests_on);
    auto pair = [](std::size_t a, std::size_t c) {
      return std::make_pair(std::min(a, c), std::max(a, c));
    };
    switch (b.role) {
      case SynthRole::Base:
      case SynthRole::Stacked:
        if (on == 0 && b.rests_on >= 0) return "supporter removed";
        stable[me] = 1;
        contact.insert(pair(on, me));
        support.insert({on, me});
        break;
      case SynthRole::Board:
        contact.insert(pair(0, me));
        contact.insert(pair(on, me));
        break;
      case SynthRole::Hover:
        stable[me] = 1;
        hover[me] = 1;  // cleared below when an observed box rests on it
        break;
      case SynthRole::False:
        intersect.insert(pair(on, me));
        break;
    }
  }
  for (std::size_t i = 0; i < L.bodies.size(); ++i) {
    const LayoutBody& b = L.bodies[i];
    const std::size_t me = scene_body[i];
    if (me == 0) continue;
    if (b.touches >= 0 && scene_body[b.touches] != 0) {
      const std::size_t other = scene_body[b.touches];
      contact.insert({std::min(me, other), std::max(me, other)});
    }
    // A hover box that carries a box is hidden without hovering (hidden_under_stack).
    if (hidden_under_stack && b.rests_on >= 0 && L.bodies[b.rests_on].role == SynthRole::Hover)
      hover[body_of(b.rests_on)] = 0;
  }
  const std::size_t n = ev.num_bodies;
  for (std::size_t a = 1; a < n; ++a) {
    if (ev.stable[a] != stable[a]) return fmt::format("stable({}) differs", a);
    if (ev.hover[a] != hover[a]) return fmt::format("hover({}) differs", a);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (ev.at(ev.contact, a, b) != contact.contains({a, b}))
        return fmt::format("contact({},{}) differs", a, b);
      if (ev.at(ev.intersect, a, b) != intersect.contains({a, b}))
        return fmt::format("intersect({},{}) differs", a, b);
    }
  // Support as rule r10 derives it from the evidence: stable both, contact, higher.
  PairSet r10;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && ev.stable[a] && ev.stable[b] && ev.at(ev.contact, a, b) &&
          ev.at(ev.higher, b, a))
        r10.insert({a, b});
  if (r10 != support) return "support differs";
  return {};
}

Pose noisy(const Pose& p, const SynthOptions& o, SynthRng& rng) {
  Eigen::Vector3d w, d;
  for (int k = 0; k < 3; ++k) w(k) = rng.normal();
  for (int k = 0; k < 3; ++k) d(k) = rng.normal();
  w *= o.pose_noise_deg * std::numbers::pi / 180.0;
  d *= o.pose_noise_mm / 1000.0;
  Pose out = p;
  if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * p.linear();
  out.translation() += d;
  return out;
}

}  // namespace

const char* synth_role_name(SynthRole r) {
  switch (r) {
    case SynthRole::Base:
      return "base";
    case SynthRole::Stacked:
      return "stacked";
    case SynthRole::Board:
      return "board";
    case SynthRole::Hover:
      return "hover";
    case SynthRole::False:
      return "false";
  }
  return "?";
}

std::string SynthOptions::validate() const {
  if (min_base < 1 || min_base > 40)
    return fmt::format("min_base: expected 1..40, got {}", min_base);
  if (max_base < min_base || max_base > 40)
    return fmt::format("max_base: expected min_base ({})..40, got {}", min_base, max_base);
  if (min_objects < 0 || min_objects > 200)
    return fmt::format("min_objects: expected 0..200, got {}", min_objects);
  if (max_objects < 0 || max_objects > 200 || (max_objects > 0 && max_objects < min_objects))
    return fmt::format("max_objects: expected 0 (any) or min_objects ({})..200, got {}",
                       min_objects, max_objects);
  if (keypoints_per_object < 0 || keypoints_per_object > 100000)
    return fmt::format("keypoints_per_object: expected 0 (all)..100000, got {}",
                       keypoints_per_object);
  for (auto [name, p] : {std::pair{"stack_probability", stack_probability},
                         {"stack3_probability", stack3_probability},
                         {"lean_probability", lean_probability},
                         {"hidden_probability", hidden_probability},
                         {"false_probability", false_probability},
                         {"false_on_table_probability", false_on_table_probability},
                         {"tower_probability", tower_probability},
                         {"touch_probability", touch_probability},
                         {"aframe_probability", aframe_probability},
                         {"prop_probability", prop_probability},
                         {"outlier_fraction", outlier_fraction}})
    if (auto e = prob_error(name, p); !e.empty()) return e;
  auto nonneg = [](const char* name, double v, double max) -> std::string {
    if (!(v >= 0.0 && v <= max)) return fmt::format("{}: expected 0..{}, got {}", name, max, v);
    return {};
  };
  if (auto e = nonneg("pose_noise_deg", pose_noise_deg, 45); !e.empty()) return e;
  if (auto e = nonneg("pose_noise_mm", pose_noise_mm, 100); !e.empty()) return e;
  if (auto e = nonneg("keypoint_noise_px", keypoint_noise_px, 100); !e.empty()) return e;
  if (!(outlier_min_px > 0 && outlier_max_px >= outlier_min_px && outlier_max_px <= 200))
    return "outlier_min_px, outlier_max_px: expected 0 < min <= max <= 200";
  if (keypoints_per_face < 1 || keypoints_per_face > 1000)
    return fmt::format("keypoints_per_face: expected 1..1000, got {}", keypoints_per_face);
  if (min_keypoints < 0) return "min_keypoints: expected >= 0";
  if (image_width < 16 || image_width > 20000 || image_height < 16 || image_height > 20000)
    return fmt::format("image_width, image_height: expected 16..20000, got {} x {}", image_width,
                       image_height);
  if (!(focal_px >= 1 && focal_px <= 1e6))
    return fmt::format("focal_px: expected 1..1e6, got {}", focal_px);
  if (!(keypoint_sigma_px > 0)) return "keypoint_sigma_px: expected > 0";
  if (!(proposal_rot_rad > 0) || !(proposal_trans_m > 0))
    return "proposal_rot_rad, proposal_trans_m: expected > 0";
  if (max_attempts < 1) return "max_attempts: expected at least 1";
  if (!(baseline_m > 0 && baseline_m <= 2))
    return fmt::format("baseline_m: expected 0 < b <= 2 m, got {}", baseline_m);
  if (!(depth_c0 >= 0 && depth_c0 <= 0.1 && depth_c2 >= 0 && depth_c2 <= 0.1 &&
        depth_c0 + depth_c2 > 0))
    return "depth_c0, depth_c2: expected 0..0.1, not both 0";
  if (auto e = evidence.validate(); !e.empty()) return "evidence." + e;
  return {};
}

SynthScene synth_scene(const SynthOptions& o, std::uint64_t seed, std::size_t index) {
  if (auto e = o.validate(); !e.empty()) throw std::invalid_argument(e);
  SynthRng layout_rng = SynthRng::stream(seed, index, kLayout);
  SynthRng key_rng = SynthRng::stream(seed, index, kKeypoints);
  SynthRng order_rng = SynthRng::stream(seed, index, kOrder);
  SynthRng subset_rng = SynthRng::stream(seed, index, kSubset);
  SynthScene out;
  for (int attempt = 1; attempt <= o.max_attempts; ++attempt) {
    const Layout L = detail::random_layout(o, layout_rng);
    const std::vector<int> order = observed_order(L, order_rng);
    Scene s;
    s.camera = synth_camera(o);
    add_synth_rig(s, o);
    s.table.T_sensor_table = detail::look_at(L.eye, L.target);
    std::vector<std::size_t> scene_body(L.bodies.size(), 0);
    std::vector<Pose> poses;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const LayoutBody& b = L.bodies[order[k]];
      SceneObject obj;
      obj.id = obj.constant = std::to_string(k + 1);
      obj.cls = b.cls;
      obj.half_extents = b.half;
      obj.pose_table = b.pose;
      obj.proposal = {o.proposal_rot_rad, o.proposal_trans_m};
      s.objects.push_back(obj);
      poses.push_back(b.pose);
      scene_body[order[k]] = k + 1;
    }
    if ((o.min_objects > 0 && static_cast<int>(order.size()) < o.min_objects) ||
        (o.max_objects > 0 && static_cast<int>(order.size()) > o.max_objects))
      continue;
    PairSet support;
    const SceneEvidence ev = compute_evidence(s, poses, o.evidence);
    if (!check_labels(L, scene_body, ev, o.hidden_under_stack, support).empty()) continue;
    // Keypoints: occluders are every real box (removed supporters included: they are in the
    // world, only not detected) and the table; false estimates occlude nothing.
    std::vector<Box> world{Box::from_pose(s.table_box_pose(), s.table.half_extents)};
    std::vector<int> world_body{-1};
    for (std::size_t i = 0; i < L.bodies.size(); ++i)
      if (L.bodies[i].role != SynthRole::False) {
        world.push_back(Box::from_pose(L.bodies[i].pose, L.bodies[i].half));
        world_body.push_back(static_cast<int>(i));
      }
    bool visible = true;
    for (std::size_t k = 0; k < order.size() && visible; ++k) {
      std::vector<Box> occluders;
      for (std::size_t w = 0; w < world.size(); ++w)
        if (world_body[w] != order[k]) occluders.push_back(world[w]);
      const LayoutBody& b = L.bodies[order[k]];
      s.objects[k].keypoints = visible_keypoints(s, L.eye, Box::from_pose(b.pose, b.half),
                                                 occluders, o.keypoints_per_face, key_rng);
      if (o.keypoints_per_object > 0)
        keep_random_subset(s.objects[k].keypoints, static_cast<std::size_t>(o.keypoints_per_object),
                           subset_rng);
      // After the subset: the other cameras and the depths see the kept model points.
      add_rig_views(s, Box::from_pose(b.pose, b.half), occluders, s.objects[k].keypoints);
      visible = static_cast<int>(s.objects[k].keypoints.model.size()) >= o.min_keypoints;
    }
    if (!visible) continue;

    // Accepted: labels, then the measurement noise (streams independent of the layout tries).
    GroundTruth gt;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const LayoutBody& b = L.bodies[order[k]];
      out.true_poses.push_back(b.pose);
      out.roles.push_back(b.role);
      out.rests_on.push_back(b.rests_on < 0 ? s.table.id
                             : scene_body[b.rests_on] == 0
                                 ? std::string("removed")
                                 : std::to_string(scene_body[b.rests_on]));
      if (b.role == SynthRole::Hover) gt.hidden_ids.push_back(s.objects[k].id);
      if (b.role == SynthRole::False) gt.false_ids.push_back(s.objects[k].id);
    }
    auto name = [&](std::size_t body) { return body == 0 ? s.table.id : s.objects[body - 1].id; };
    for (const auto& [a, b] : support) gt.support.emplace_back(name(a), name(b));
    s.ground_truth = gt;
    for (const LayoutBody& b : L.bodies)
      if (b.removed) {
        SceneObject r;
        r.id = "removed";
        r.cls = b.cls;
        r.half_extents = b.half;
        r.pose_table = b.pose;
        out.removed.push_back(r);
      }
    SynthRng pixel_rng = SynthRng::stream(seed, index, kPixelNoise);
    SynthRng pose_rng = SynthRng::stream(seed, index, kPoseNoise);
    SynthRng outlier_rng = SynthRng::stream(seed, index, kOutliers);
    SynthRng rig_rng = SynthRng::stream(seed, index, kRigNoise);
    SynthRng rig_outlier_rng = SynthRng::stream(seed, index, kRigOutliers);
    for (auto& obj : s.objects) {
      perturb_keypoints(obj.keypoints, s.camera, o, pixel_rng, outlier_rng);
      perturb_rig_views(obj.keypoints, s, o, rig_rng, rig_outlier_rng);
      obj.pose_table = noisy(obj.pose_table, o, pose_rng);
    }
    out.scene = std::move(s);
    out.attempts = attempt;
    out.scene.provenance_json = synth_provenance_json(out, o, seed, index);
    return out;
  }
  throw SynthError(fmt::format("scene {} of seed {}: no layout matched its labels in {} attempts",
                               index, seed, o.max_attempts));
}

}  // namespace ksmc::scene
