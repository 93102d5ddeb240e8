#include "scene/analysis/ddmcmc_moves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "scene/analysis/numeric.hpp"
#include "scene/analysis/pnp.hpp"
#include "scene/analysis/pose_delta.hpp"

namespace ksmc::scene {

using detail::kInf;
using detail::log_add;

HypothesisJumps::HypothesisJumps(const Scene& scene, const Likelihood& likelihood,
                                 double noise_scale) {
  objects_.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    ObjectJumps& j = objects_[i];
    j.sr = noise_scale * o.proposal.rot_rad;
    j.st = noise_scale * o.proposal.trans_m;
    if (o.hypotheses.empty()) continue;
    bool all_scored = o.score.has_value();
    for (const auto& h : o.hypotheses) all_scored = all_scored && h.score.has_value();
    std::vector<double> w{all_scored ? *o.score : 1.0};
    j.anchors.push_back(o.pose_table);
    for (const auto& h : o.hypotheses) {
      j.anchors.push_back(h.pose_table);
      w.push_back(all_scored ? *h.score : 1.0);
    }
    double total = 0;
    for (double x : w) total += x;
    for (double x : w)
      j.log_weights.push_back(total > 0 ? std::log(x / total)
                                        : -std::log(static_cast<double>(w.size())));
    if (likelihood.uses_keypoints(i))
      for (Pose& a : j.anchors) a = refine_pose(likelihood, i, a);
  }
}

Pose HypothesisJumps::propose(std::size_t i, std::mt19937_64& rng) const {
  const ObjectJumps& j = objects_[i];
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double u = uniform(rng);
  std::size_t h = 0;
  double acc = 0;
  for (; h + 1 < j.anchors.size(); ++h) {
    acc += std::exp(j.log_weights[h]);
    if (u < acc) break;
  }
  PoseDelta x;
  for (int k = 0; k < 3; ++k) x(k) = j.sr * n01(rng);
  for (int k = 3; k < 6; ++k) x(k) = j.st * n01(rng);
  return apply_pose_delta(j.anchors[h], x);
}

double HypothesisJumps::log_density(std::size_t i, const Pose& pose) const {
  const ObjectJumps& j = objects_[i];
  const double norm = -3 * std::log(j.sr * std::sqrt(2 * std::numbers::pi)) -
                      3 * std::log(j.st * std::sqrt(2 * std::numbers::pi));
  double out = -kInf;
  for (std::size_t h = 0; h < j.anchors.size(); ++h) {
    const PoseDelta d = pose_delta_between(j.anchors[h], pose);
    out = log_add(out, j.log_weights[h] + norm - d.head<3>().squaredNorm() / (2 * j.sr * j.sr) -
                           d.tail<3>().squaredNorm() / (2 * j.st * j.st));
  }
  return out;
}

double jump_log_acceptance(double log_posterior_current, double log_posterior_proposal,
                           double log_q_current, double log_q_proposal) {
  if (log_posterior_proposal == -kInf) return -kInf;
  if (log_posterior_current == -kInf) return kInf;
  // log q is computed in log space, so it stays finite far from every anchor (no underflow).
  return (log_posterior_proposal + log_q_current) - (log_posterior_current + log_q_proposal);
}

}  // namespace ksmc::scene
