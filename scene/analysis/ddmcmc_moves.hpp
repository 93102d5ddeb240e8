#pragma once
/// Data-driven jump moves from the pose estimator's hypotheses (Tu & Zhu's DDMCMC: proposals
/// computed from the data, with their proposal probability in the Metropolis-Hastings ratio).
///
/// Each object with hypotheses has a set of anchors: its estimate and every hypothesis, each
/// refined on the object's observations when it has some (scene/analysis/pnp.hpp refine_pose).
/// A jump of object i draws anchor h with probability pi_h (proportional to the scores when the
/// estimate and every hypothesis have one, else uniform) and puts the object at the anchor moved
/// by Gaussian noise of the object's proposal_sigma:
///   q(x') = sum_h pi_h N(omega_h(x'); 0, sr^2 I) N(d_h(x'); 0, st^2 I),
/// omega_h and d_h the rotation vector and translation from anchor h to x'. The proposal does not
/// depend on the current state (an independence proposal), so the move is accepted with
///   min(1, p(x'|D) q(x) / (p(x|D) q(x'))),
/// which leaves the posterior invariant. (The Jacobian of the exponential map is taken as 1: the
/// sigmas are a few degrees.)

#include <optional>
#include <random>
#include <vector>

#include "scene/analysis/likelihood.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

class HypothesisJumps {
 public:
  /// `noise_scale` multiplies every proposal_sigma, as for the Gaussian candidates.
  HypothesisJumps(const Scene& scene, const Likelihood& likelihood, double noise_scale);

  /// True when object i has at least one hypothesis (two anchors).
  [[nodiscard]] bool has(std::size_t i) const { return objects_[i].anchors.size() >= 2; }
  /// Draws x' ~ q for object i.
  [[nodiscard]] Pose propose(std::size_t i, std::mt19937_64& rng) const;
  /// log q(pose) for object i.
  [[nodiscard]] double log_density(std::size_t i, const Pose& pose) const;
  /// The anchors of object i (table frame), the estimate first.
  [[nodiscard]] const std::vector<Pose>& anchors(std::size_t i) const {
    return objects_[i].anchors;
  }

 private:
  struct ObjectJumps {
    std::vector<Pose> anchors;
    std::vector<double> log_weights;
    double sr = 0.02, st = 0.005;
  };
  std::vector<ObjectJumps> objects_;
};

/// log of the MH ratio of a jump: (log posterior of the proposal + log q(current)) - (log
/// posterior of the current state + log q(proposal)), with the conventions of
/// log_acceptance_ratio for states of posterior 0.
[[nodiscard]] double jump_log_acceptance(double log_posterior_current,
                                         double log_posterior_proposal, double log_q_current,
                                         double log_q_proposal);

}  // namespace ksmc::scene
