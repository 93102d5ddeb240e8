#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <opencv2/core.hpp>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {
namespace {

struct Hypothesis {
  Pose pose;
  int inliers = 0;
};

std::vector<int> inliers_of(const Pose& pose, const std::vector<Correspondence>& all,
                            const std::vector<int>& corr, const DbObject& object, double tol) {
  std::vector<int> out;
  for (int k : corr) {
    const Correspondence& c = all[static_cast<std::size_t>(k)];
    if ((pose * object.point(c.db_point) - c.sensor).norm() <= tol) out.push_back(k);
  }
  return out;
}

double angle_deg(const Pose& a, const Pose& b) {
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) * 180.0 / std::numbers::pi;
}

/// True when the triple's pairwise distances agree in the model and in the sensor frame and
/// the model triangle is not degenerate.
bool consistent_triple(const std::array<int, 3>& t, const std::vector<Correspondence>& all,
                       const DbObject& object, double tol) {
  std::array<Eigen::Vector3d, 3> m, s;
  for (int i = 0; i < 3; ++i) {
    const Correspondence& c = all[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])];
    m[static_cast<std::size_t>(i)] = object.point(c.db_point);
    s[static_cast<std::size_t>(i)] = c.sensor;
  }
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>((i + 1) % 3);
    const double dm = (m[a] - m[b]).norm(), ds = (s[a] - s[b]).norm();
    if (dm < 0.005 || std::abs(dm - ds) > 2 * tol) return false;
  }
  return (m[1] - m[0]).cross(m[2] - m[0]).norm() > 1e-5;  // area above 5 mm^2 * 2
}

}  // namespace

Pose rigid_fit(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& sensor) {
  Pose p = Pose::Identity();
  p.matrix() = Eigen::umeyama(model, sensor, false);
  return p;
}

std::vector<PoseCluster> pose_clusters(const std::vector<Correspondence>& all,
                                       const std::vector<int>& corr, const DbObject& object,
                                       const DetectOptions& options, std::uint64_t seed) {
  std::vector<PoseCluster> out;
  const int n = static_cast<int>(corr.size());
  if (n < 3) return out;
  cv::RNG rng(seed);
  // Most matches of an object are often wrong (similar shapes elsewhere in the image), so
  // triples are drawn from pairs that agree: matches whose distance in the sensor frame is that
  // of their model points (within 2 x inlier_m; both at most the box's diagonal apart). The
  // first match at random, the second among its partners, the third among the partners of both.
  const double diagonal = 2 * object.half_extents.norm() + options.inlier_m;
  std::vector<std::vector<int>> partners(static_cast<std::size_t>(n));
  std::vector<std::vector<char>> agree(static_cast<std::size_t>(n),
                                       std::vector<char>(static_cast<std::size_t>(n), 0));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Correspondence& a = all[static_cast<std::size_t>(corr[static_cast<std::size_t>(i)])];
      const Correspondence& b = all[static_cast<std::size_t>(corr[static_cast<std::size_t>(j)])];
      const double ds = (a.sensor - b.sensor).norm();
      const double dm = (object.point(a.db_point) - object.point(b.db_point)).norm();
      if (ds > diagonal || dm < 0.005 || std::abs(ds - dm) > 2 * options.inlier_m) continue;
      partners[static_cast<std::size_t>(i)].push_back(j);
      partners[static_cast<std::size_t>(j)].push_back(i);
      agree[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = 1;
      agree[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = 1;
    }
  std::vector<Hypothesis> hyps;
  for (int it = 0; it < options.iterations; ++it) {
    const int i = rng.uniform(0, n);
    const auto& pi = partners[static_cast<std::size_t>(i)];
    if (pi.size() < 2) continue;
    const int j = pi[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(pi.size())))];
    std::vector<int> common;
    for (int k : pi)
      if (k != j && agree[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] != 0)
        common.push_back(k);
    if (common.empty()) continue;
    const int k = common[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(common.size())))];
    std::array<int, 3> t{corr[static_cast<std::size_t>(i)], corr[static_cast<std::size_t>(j)],
                         corr[static_cast<std::size_t>(k)]};
    if (!consistent_triple(t, all, object, options.inlier_m)) continue;
    const Pose pose = fit_correspondences({t[0], t[1], t[2]}, all, object);
    const int inl = static_cast<int>(inliers_of(pose, all, corr, object, options.inlier_m).size());
    if (inl >= 3) hyps.push_back({pose, inl});
  }
  std::stable_sort(hyps.begin(), hyps.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.inliers > b.inliers; });
  // Greedy clustering: a hypothesis joins the first cluster whose seed pose is near it.
  std::vector<Pose> seeds;
  std::vector<int> members;
  for (const auto& h : hyps) {
    bool joined = false;
    for (std::size_t c = 0; c < seeds.size() && !joined; ++c)
      if ((seeds[c].translation() - h.pose.translation()).norm() < options.cluster_m &&
          angle_deg(seeds[c], h.pose) < options.cluster_deg) {
        ++members[c];
        joined = true;
      }
    if (!joined) {
      seeds.push_back(h.pose);
      members.push_back(1);
    }
  }
  // Refine each cluster on its inliers: fit, re-select with the tolerance, fit again.
  const double radius = object.half_extents.norm() + options.inlier_m;
  for (std::size_t c = 0; c < seeds.size(); ++c) {
    Pose pose = seeds[c];
    std::vector<int> inl = inliers_of(pose, all, corr, object, options.inlier_m);
    for (int round = 0; round < 4 && inl.size() >= 3; ++round) {
      pose = fit_correspondences(inl, all, object);
      const double tol = round < 2 ? options.inlier_m : options.inlier_m * 0.6;
      std::vector<int> next = inliers_of(pose, all, corr, object, tol);
      if (next.size() < 3) break;
      inl = std::move(next);
    }
    if (static_cast<int>(inl.size()) < options.min_inliers) continue;
    pose = fit_correspondences(inl, all, object);
    int near = 0;
    for (int k : corr)
      if ((all[static_cast<std::size_t>(k)].sensor - pose.translation()).norm() <= radius) ++near;
    PoseCluster pc;
    pc.sensor_from_object = pose;
    pc.inliers = std::move(inl);
    pc.members = members[c];
    pc.score = near > 0 ? std::min(1.0, static_cast<double>(pc.inliers.size()) / near) : 0.0;
    out.push_back(std::move(pc));
  }
  std::stable_sort(out.begin(), out.end(), [](const PoseCluster& a, const PoseCluster& b) {
    return a.inliers.size() > b.inliers.size();
  });
  // Clusters that are the same pose after refinement are one.
  std::vector<PoseCluster> unique;
  for (auto& pc : out) {
    bool dup = false;
    for (const auto& u : unique)
      if ((u.sensor_from_object.translation() - pc.sensor_from_object.translation()).norm() <
              options.cluster_m / 4 &&
          angle_deg(u.sensor_from_object, pc.sensor_from_object) < options.cluster_deg / 4)
        dup = true;
    if (!dup) unique.push_back(std::move(pc));
  }
  return unique;
}

Pose fit_correspondences(const std::vector<int>& idx, const std::vector<Correspondence>& all,
                         const DbObject& object) {
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(idx.size()));
  Eigen::Matrix3Xd s(3, static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const Correspondence& c = all[static_cast<std::size_t>(idx[i])];
    m.col(static_cast<Eigen::Index>(i)) = object.point(c.db_point);
    s.col(static_cast<Eigen::Index>(i)) = c.sensor;
  }
  return rigid_fit(m, s);
}

}  // namespace ksmc::scene
