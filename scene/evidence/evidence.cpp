#include "scene/evidence/evidence.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scene/evidence/fcl_box.hpp"

namespace ksmc::scene {
namespace {

// Millimetres with two decimals; values that round to zero print as 0.00 (never -0.00).
std::string mm(double metres) {
  const double v = metres * 1000.0;
  return fmt::format("{:.2f} mm", std::abs(v) < 0.005 ? 0.0 : v);
}

// Contact kind from the number of vertices of either box that lie on the other one (within the
// pair's gap plus 0.5 mm): 1 vertex, 2 on one edge, 3 or more on a face; none: crossing edges.
ContactKind contact_kind(const Box& a, const Box& b, double gap) {
  const double tol = std::max(gap, 0.0) + 5e-4;
  auto count = [tol](const Box& from, const Box& onto) {
    int n = 0;
    for (const auto& v : from.vertices()) n += point_box_distance(onto, v) <= tol ? 1 : 0;
    return n;
  };
  const int k = std::max(count(a, b), count(b, a));
  if (k >= 3) return ContactKind::Face;
  if (k == 1) return ContactKind::Vertex;
  return ContactKind::Edge;  // two vertices on one edge, or two edges crossing
}

// EvidenceOptions::rest_heights: drops the contacts of stable objects with supports whose rest
// top lies more than the contact distance below that of their highest support (see the header).
// Needs ev.stable, ev.contact and ev.higher; updates ev.contact and the pairs' entries.
void drop_overhang_contacts(const Scene& scene, const std::vector<Box>& bodies,
                            const EvidenceOptions& options, bool explain, SceneEvidence& ev) {
  const std::size_t n = bodies.size();
  // Objects bottom-up: a support is higher-than-related, so its centre is lower.
  std::vector<std::size_t> order;
  for (std::size_t a = 1; a < n; ++a) order.push_back(a);
  std::sort(order.begin(), order.end(), [&bodies](std::size_t x, std::size_t y) {
    return bodies[x].centre.z() < bodies[y].centre.z();
  });
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> rest_top(n, unknown);
  rest_top[0] = bodies[0].max_z();
  auto pair_index = [n](std::size_t a, std::size_t b) {  // index of the pair in ev.pairs
    if (a > b) std::swap(a, b);
    return a * n - a * (a + 1) / 2 + (b - a - 1);
  };
  auto name = [&scene](std::size_t body) {
    return body == 0 ? scene.table.id : scene.objects[body - 1].id;
  };
  std::vector<std::size_t> supports;
  for (const std::size_t a : order) {
    if (!ev.stable[a]) continue;
    supports.clear();
    double highest = -std::numeric_limits<double>::infinity();
    std::size_t top_support = n;
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a || !ev.stable[b] || !ev.at(ev.contact, a, b) || !ev.at(ev.higher, a, b)) continue;
      supports.push_back(b);
      if (!std::isnan(rest_top[b]) && rest_top[b] > highest) {
        highest = rest_top[b];
        top_support = b;
      }
    }
    if (top_support == n) continue;  // rests on nothing stable of known height
    rest_top[a] = highest + rest_extent(bodies[a]);
    for (const std::size_t b : supports) {
      if (std::isnan(rest_top[b])) continue;
      const double drop = highest - rest_top[b];
      if (!(drop > options.contact_distance_m)) continue;
      ev.contact[a * n + b] = ev.contact[b * n + a] = 0;
      PairEvidence& pe = ev.pairs[pair_index(a, b)];
      pe.contact = false;
      pe.kind = ContactKind::None;
      if (explain)
        pe.reason = fmt::format(
            "apart (rest heights): {} rests on {}, whose top is {} above the top of {}, more "
            "than the contact distance {} (measured: {})",
            name(a), name(top_support), mm(drop), name(b), mm(options.contact_distance_m),
            pe.reason);
    }
  }
}

}  // namespace

std::string EvidenceOptions::validate() const {
  if (!(std::isfinite(contact_distance_m) && contact_distance_m >= 0))
    return fmt::format("contact_distance_m: must be a finite number >= 0, got {}",
                       contact_distance_m);
  if (!(std::isfinite(intersect_depth_m) && intersect_depth_m >= 0))
    return fmt::format("intersect_depth_m: must be a finite number >= 0, got {}",
                       intersect_depth_m);
  if (!(vertical_angle_rad >= 0 && vertical_angle_rad < std::numbers::pi / 4))
    return fmt::format("vertical_angle_rad: must be in [0, pi/4), got {}", vertical_angle_rad);
  // A negative margin would let higher() be symmetric (rule r6 forbids it).
  if (!(std::isfinite(higher_margin_m) && higher_margin_m >= 0))
    return fmt::format("higher_margin_m: must be a finite number >= 0, got {}", higher_margin_m);
  if (!std::isfinite(higher_overlap_m))
    return fmt::format("higher_overlap_m: must be a finite number, got {}", higher_overlap_m);
  if (!(std::isfinite(uncertainty_k) && uncertainty_k >= 0))
    return fmt::format("uncertainty_k: must be a finite number >= 0, got {}", uncertainty_k);
  if (!std::isfinite(intersect_uncertainty_k))
    return fmt::format("intersect_uncertainty_k: must be a finite number, got {}",
                       intersect_uncertainty_k);
  if (tilt_dof != 1 && tilt_dof != 2)
    return fmt::format("tilt_dof: must be 1 or 2, got {}", tilt_dof);
  return {};
}

std::optional<TestScope> parse_test_scope(const std::string& name) {
  if (name == "pair" || name == "object") return TestScope::Single;
  if (name == "scene") return TestScope::Scene;
  return std::nullopt;
}

const char* test_scope_name(TestScope s) { return s == TestScope::Scene ? "scene" : "single"; }

double sidak_k(double k, std::size_t tests) {
  if (tests <= 1 || !(k > 0)) return k;
  // Per test alpha_m = 1 - (1 - alpha)^(1/m) with alpha = 1 - Phi(k), then K = Phi^-1(1 -
  // alpha_m); Phi(-x) = erfc(x / sqrt 2) / 2 and the complement keep the tails exact.
  const double alpha = 0.5 * std::erfc(k / std::numbers::sqrt2);
  const double alpha_m = -std::expm1(std::log1p(-alpha) / static_cast<double>(tests));
  if (!(alpha_m > 0)) return k;  // k beyond double's tail: no test fails at it anyway
  return boost::math::quantile(boost::math::complement(boost::math::normal(), alpha_m));
}

double scene_intersect_k(const EvidenceOptions& options, std::size_t num_objects) {
  const double k =
      options.intersect_uncertainty_k < 0 ? options.uncertainty_k : options.intersect_uncertainty_k;
  return options.intersect_scope == TestScope::Scene ? sidak_k(k, num_objects) : k;
}

double scene_contact_k(const EvidenceOptions& options, std::size_t num_objects) {
  return options.contact_scope == TestScope::Scene ? sidak_k(options.uncertainty_k, num_objects)
                                                   : options.uncertainty_k;
}

double scene_tilt_k(const EvidenceOptions& options, std::size_t num_objects) {
  const double k = options.tilt_scope == TestScope::Scene
                       ? sidak_k(options.uncertainty_k, num_objects)
                       : options.uncertainty_k;
  return tilt_test_k(k, options.tilt_dof);
}

double tilt_test_k(double k, int dof) {
  if (dof != 2 || !(k > 0)) return k;
  // The 2-D Gaussian's magnitude (Rayleigh) exceeds r sigmas with probability exp(-r^2 / 2);
  // set that to the 1-D two-sided tail erfc(k / sqrt 2).
  return std::sqrt(-2.0 * std::log(std::erfc(k / std::numbers::sqrt2)));
}

const char* contact_kind_name(ContactKind k) {
  switch (k) {
    case ContactKind::Vertex:
      return "vertex";
    case ContactKind::Edge:
      return "edge";
    case ContactKind::Face:
      return "face";
    case ContactKind::None:
      break;
  }
  return "none";
}

namespace {

/// classify_pair with the contact and intersect K given (scene_contact_k, scene_intersect_k).
PairEvidence classify_pair_at(const Box& a, const Box& b, const EvidenceOptions& options,
                              double k_contact, double k_depth, bool explain,
                              const Eigen::Matrix3d* covariance_sum) {
  PairEvidence pe;
  const bool scaled = covariance_sum != nullptr && options.uncertainty_k > 0;
  // The largest contact tolerance over all directions, for the early rejections.
  double tol = options.contact_distance_m;
  if (scaled) {
    const double lambda_max =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(*covariance_sum, Eigen::EigenvaluesOnly)
            .eigenvalues()(2);
    tol = std::max(tol, k_contact * std::sqrt(std::max(0.0, lambda_max)));
  }
  double depth_tol = options.intersect_depth_m;
  // 1. Bounding spheres: a cheap lower bound of the distance.
  const double sphere_gap = (b.centre - a.centre).norm() - a.radius() - b.radius();
  if (sphere_gap > tol) {
    pe.distance = sphere_gap;
    pe.exact = false;
    if (explain)
      pe.reason = fmt::format("apart: gap >= {} (bounding spheres) > {}", mm(sphere_gap), mm(tol));
    return pe;
  }
  // 2. Separating axes: a positive gap is a lower bound of the distance, a non-positive one is
  // minus the exact penetration depth.
  const SatResult sat = sat_box_box(a, b);
  if (scaled) {
    // The tolerances along the separating axis (the direction the gap or the depth is measured).
    const double sigma = std::sqrt(std::max(0.0, sat.axis.dot(*covariance_sum * sat.axis)));
    tol = std::max(options.contact_distance_m, k_contact * sigma);
    depth_tol = std::max(options.intersect_depth_m, k_depth * sigma);
  }
  if (sat.separation > tol) {
    pe.distance = sat.separation;
    pe.exact = false;
    if (explain)
      pe.reason = fmt::format("apart: gap >= {} (separating axis {}) > {}", mm(sat.separation),
                              sat.axis_index, mm(tol));
    return pe;
  }
  if (sat.separation > 0) {
    // 3. Separated by at most the tolerance along an axis: the exact distance decides. GJK may
    // report a collision for a hair-thin gap; the true distance is never below the SAT gap.
    const double d = std::max(fcl_box_distance(a, b), sat.separation);
    pe.distance = d;
    if (d <= tol) {
      pe.contact = true;
      pe.kind = contact_kind(a, b, d);
      if (explain)
        pe.reason = fmt::format("contact ({}): gap {} <= contact distance {}",
                                contact_kind_name(pe.kind), mm(d), mm(tol));
    } else if (explain) {
      pe.reason = fmt::format("apart: gap {} > contact distance {}", mm(d), mm(tol));
    }
    return pe;
  }
  // 4. Overlapping or touching.
  const double depth = -sat.separation;
  pe.distance = -depth;
  if (box_contains(b, a) || box_contains(a, b)) {
    pe.intersect = true;
    pe.contained = true;
    if (explain)
      pe.reason = fmt::format("intersect: one box inside the other (depth {})", mm(depth));
    return pe;
  }
  if (depth > depth_tol) {
    pe.intersect = true;
    if (explain)
      pe.reason = fmt::format("intersect: depth {} > intersect depth {}", mm(depth), mm(depth_tol));
    return pe;
  }
  pe.contact = true;
  pe.kind = contact_kind(a, b, 0.0);
  if (explain)
    pe.reason = fmt::format("contact ({}): touching, depth {} <= intersect depth {}",
                            contact_kind_name(pe.kind), mm(depth), mm(depth_tol));
  return pe;
}

}  // namespace

PairEvidence classify_pair(const Box& a, const Box& b, const EvidenceOptions& options, bool explain,
                           const Eigen::Matrix3d* covariance_sum) {
  return classify_pair_at(a, b, options, options.uncertainty_k, scene_intersect_k(options, 1),
                          explain, covariance_sum);
}

double rest_extent(const Box& box) {
  int k = 0;
  box.axes.row(2).cwiseAbs().maxCoeff(&k);
  return 2 * box.half_extents(k);
}

bool is_stable(const Box& box, const EvidenceOptions& options) {
  // Paper: "any edge of an object OBB is parallel to the vertical axis of the table". The edges
  // are the box axes; |axis . z| = cos(angle to z).
  return box.axes.row(2).cwiseAbs().maxCoeff() >= std::cos(options.vertical_angle_rad);
}

double footprint_overlap(const Box& a, const Box& b) {
  const auto va = a.vertices(), vb = b.vertices();
  double overlap = std::numeric_limits<double>::infinity();
  for (const Box* box : {&a, &b})
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector2d axis = box->axes.col(k).head<2>();
      if (axis.norm() < 0.2) continue;  // a (nearly) vertical axis: no footprint edge
      axis.normalize();
      auto interval = [&axis](const std::array<Eigen::Vector3d, 8>& v) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& p : v) {
          const double t = axis.dot(p.head<2>());
          lo = std::min(lo, t);
          hi = std::max(hi, t);
        }
        return std::pair{lo, hi};
      };
      const auto [alo, ahi] = interval(va);
      const auto [blo, bhi] = interval(vb);
      overlap = std::min(overlap, std::min(ahi, bhi) - std::max(alo, blo));
    }
  return overlap;
}

bool is_higher(const Box& a, const Box& b, const EvidenceOptions& options) {
  const double zb = options.higher_rule == HigherRule::Centre ? b.centre.z() : b.max_z();
  if (!(a.centre.z() > zb + options.higher_margin_m)) return false;
  return options.higher_overlap_m < 0 || footprint_overlap(a, b) > options.higher_overlap_m;
}

std::vector<Box> scene_bodies(const Scene& scene, std::span<const Pose> object_poses) {
  if (object_poses.size() != scene.objects.size())
    throw std::invalid_argument(fmt::format("scene_bodies: {} poses for {} objects",
                                            object_poses.size(), scene.objects.size()));
  std::vector<Box> bodies;
  bodies.reserve(scene.objects.size() + 1);
  bodies.push_back(Box::from_pose(scene.table_box_pose(), scene.table.half_extents));
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    bodies.push_back(Box::from_pose(object_poses[i], scene.objects[i].half_extents));
  return bodies;
}

SceneEvidence compute_evidence(const Scene& scene, std::span<const Pose> object_poses,
                               const EvidenceOptions& options, bool explain) {
  const std::vector<Box> bodies = scene_bodies(scene, object_poses);
  const std::size_t n = bodies.size();
  SceneEvidence ev;
  ev.num_bodies = n;
  ev.stable.assign(n, 0);
  ev.hover.assign(n, 0);
  ev.contact.assign(n * n, 0);
  ev.intersect.assign(n * n, 0);
  ev.higher.assign(n * n, 0);
  ev.pairs.reserve(n * (n - 1) / 2);
  std::vector<std::uint8_t> touched(n, 0);
  // Pose uncertainty per body (0 = the table, which has none).
  const bool scaled =
      options.uncertainty_k > 0 && options.position_covariance.size() == object_poses.size();
  auto covariance = [&](std::size_t body) -> Eigen::Matrix3d {
    return body == 0 ? Eigen::Matrix3d::Zero() : options.position_covariance[body - 1];
  };
  EvidenceOptions stable_options;  // is_stable reads only the vertical angle
  const double tilt_k = scene_tilt_k(options, object_poses.size());
  for (std::size_t a = 0; a < n; ++a) {
    // The table is stable by definition (rule r9 requires it) and does not hover.
    stable_options.vertical_angle_rad = options.vertical_angle_rad;
    if (a > 0 && options.uncertainty_k > 0 && a - 1 < options.tilt_sigma_rad.size())
      stable_options.vertical_angle_rad = std::clamp(
          tilt_k * options.tilt_sigma_rad[a - 1], options.vertical_angle_rad, std::numbers::pi / 4);
    ev.stable[a] = a == 0 || is_stable(bodies[a], stable_options) ? 1 : 0;
  }
  // The Scene scope's K covers the resting contacts (a stable box on a stable support); a pair
  // with a tilted box keeps the K of a single test.
  const double resting_contact_k = scene_contact_k(options, object_poses.size());
  const double resting_intersect_k = scene_intersect_k(options, object_poses.size());
  const double single_k = scene_intersect_k(options, 1);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      Eigen::Matrix3d cov_sum;
      if (scaled) cov_sum = covariance(a) + covariance(b);
      const bool resting = ev.stable[a] != 0 && ev.stable[b] != 0;
      const double contact_k = resting ? resting_contact_k : options.uncertainty_k;
      const double intersect_k = resting ? resting_intersect_k : single_k;
      PairEvidence pe = classify_pair_at(bodies[a], bodies[b], options, contact_k, intersect_k,
                                         explain, scaled ? &cov_sum : nullptr);
      pe.a = static_cast<std::uint32_t>(a);
      pe.b = static_cast<std::uint32_t>(b);
      if (pe.contact) ev.contact[a * n + b] = ev.contact[b * n + a] = 1;
      if (pe.intersect) ev.intersect[a * n + b] = ev.intersect[b * n + a] = 1;
      ev.pairs.push_back(std::move(pe));
    }
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && is_higher(bodies[a], bodies[b], options)) ev.higher[a * n + b] = 1;
  if (options.rest_heights) drop_overhang_contacts(scene, bodies, options, explain, ev);
  for (const PairEvidence& pe : ev.pairs)
    if (pe.contact || pe.intersect) touched[pe.a] = touched[pe.b] = 1;
  for (std::size_t a = 1; a < n; ++a) ev.hover[a] = touched[a] ? 0 : 1;
  return ev;
}

SceneEvidence compute_evidence(const Scene& scene, const EvidenceOptions& options, bool explain) {
  std::vector<Pose> poses;
  poses.reserve(scene.objects.size());
  for (const auto& o : scene.objects) poses.push_back(o.pose_table);
  return compute_evidence(scene, poses, options, explain);
}

}  // namespace ksmc::scene
