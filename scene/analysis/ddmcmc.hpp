#pragma once
/// Knowledge-supervised data-driven MCMC (paper, "Data Driven MCMC"). In iteration t with pose
/// estimate e_{t,0}: n candidates e_{t,i} by Gaussian noise on e_{t,0} (one object or all objects,
/// noise from each object's proposal_sigma), optionally a data-driven candidate (the PnP fit of
/// the object's keypoints), all weighted by the likelihood w(e) = p(D|e); the best e* becomes the
/// proposal; its scene graph M_{t+1} and prior are computed, and it is accepted with probability
///   min(1, P(M_{t+1}|D) Q(M_t|M_{t+1}) / (P(M_t|D) Q(M_{t+1}|M_t)))
/// with Q(M_{t+1}|M_t) = w(e*) / (sum_i w(e_{t,i}) + w(e_{t,0})) and
///      Q(M_t|M_{t+1}) = w(e_{t,0}) / (same sum),
/// everything in log space with log-sum-exp. The result is the chain's maximum a posteriori
/// state M* = argmax p(M|D) (paper, eq. 2) and its last state.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene/analysis/likelihood.hpp"
#include "scene/analysis/prior.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// Which objects one iteration moves.
enum class MoveMode {
  PerObject,  ///< one object per iteration, in turn (round robin over the objects)
  Joint,      ///< every object at once
};

struct DdmcmcOptions {
  /// MH iterations (each proposes one move). Default 120: with per-object moves that is 20 sweeps
  /// over a six-object scene, after which the best posterior no longer changes on the examples.
  std::uint32_t iterations = 120;
  /// With per-object moves, at least this many sweeps over the objects: the chain runs
  /// max(iterations, min_sweeps * objects) iterations, so that every object of a large scene is
  /// moved as often as in a small one (default 8: unchanged up to 15 objects, 240 iterations at
  /// 30). 0: exactly `iterations`.
  std::uint32_t min_sweeps = 8;
  /// Convergence stop: with per-object moves, the chain stops after a sweep when the best
  /// posterior has not improved in this many whole sweeps (after at least two sweeps); reported
  /// as DdmcmcResult::converged. 0 (default): off, the chain runs all its iterations.
  std::uint32_t stall_sweeps = 0;
  /// Gaussian candidates per iteration (the paper's n). Default 20.
  std::uint32_t candidates = 20;
  /// Multiplies every object's proposal_sigma (rotation and translation). Default 1.
  double noise_scale = 1.0;
  /// Seed of the chain; the same seed gives the same chain.
  std::uint64_t seed = 1;
  MoveMode moves = MoveMode::PerObject;
  /// Offer the PnP fit of the moved object's keypoints (OpenCV solvePnP, iterative, from the
  /// measured pose; objects with at least 4 keypoints) as one more candidate: always in the first
  /// sweep (every object once; the first iteration for joint moves), later with probability
  /// pnp_rate per iteration. It is the likelihood maximum, so it wins whenever it is offered;
  /// offering it always would pin the chain to it and stop the prior from acting. Default on.
  bool pnp_candidate = true;
  /// Probability of offering the PnP candidate after the first sweep. Default 0.1.
  double pnp_rate = 0.1;
  /// Fraction of the candidates of an object with a PnP fit that are drawn from the Laplace
  /// approximation of its keypoint likelihood (a Gaussian around the PnP fit whose covariance is
  /// the inverse of the negative Hessian of the log-likelihood), the rest by Gaussian noise on
  /// the current pose. These candidates explore the directions the keypoints hardly constrain
  /// (mostly depth), where the rules can repair the scene graph at little cost in likelihood.
  /// Default 0.5; 0 gives the paper's Gaussian noise only.
  double data_driven_fraction = 0.5;
  /// Per-object moves of an object with a Laplace approximation also offer the current pose and
  /// the PnP fit, each as it is and turned upright (its box axis nearest the table normal made
  /// vertical, the smallest rotation), slid along the direction the keypoints constrain least
  /// (mostly depth) until the box rests on the table or on the box below it (within 3 sigma of
  /// that direction); upright poses with no support in reach are offered unslid. Default on.
  bool snap_candidate = true;
  /// Per-object moves of an object with a Laplace approximation whose box interpenetrates another
  /// body also offer the current pose and the PnP fit slid along the weak direction by the
  /// smallest shift (0.5 mm steps, within 3 sigma) after which it interpenetrates nothing (the
  /// evidence tolerances below decide). Default on.
  bool resolve_candidate = true;
  /// Probability that a per-object move of an object with hypotheses is a data-driven jump to
  /// one of them instead (scene/analysis/ddmcmc_moves.hpp: an independence proposal whose
  /// density enters the MH ratio). Default 0.2. Objects without hypotheses draw nothing for it,
  /// so their chains are those of earlier versions.
  double hypothesis_rate = 0.2;
  /// Probability that a per-object move (not a hypothesis jump) is a ray snap instead
  /// (scene/analysis/ray_snap.hpp: object i moved along its line of sight to where it rests on
  /// the first support surface, a Metropolis-within-Gibbs update whose proposal density enters
  /// the MH ratio). 0 (the library's default): off, the chain draws nothing for it.
  double snap_rate = 0;
  /// The ray snap's spread around the rest position, metres. Default 1 mm.
  double snap_sigma_m = 0.001;
  /// The ray snap proposal's weight on the rest position (the rest on the object's fit).
  /// Default 0.5.
  double snap_weight = 0.5;
  /// Weight of a candidate, for choosing the proposal and in the Q terms of the MH ratio. false
  /// (the paper): its likelihood p(D|e). true: its posterior p(D|e) p(M(e)), the likelihood times
  /// the prior of the candidate's scene graph, so that among candidates the keypoints hardly tell
  /// apart (mostly along the line of sight) the physically plausible one becomes the proposal;
  /// with likelihood weights the knowledge-driven candidates above win only when they are also
  /// the likelihood maximum, which they almost never are. Default false: measured on the hard
  /// sets (docs/scene-eval.md) it helps with the paper's fixed tolerances (Fig. 1-like 4 -> 7 of
  /// 20) but not with the uncertainty-scaled ones, and it evaluates the prior of every candidate
  /// (about 10x the time at 30 objects).
  bool posterior_weights = false;
  /// Rounds of a greedy polish of the best state after the chain: each object with a data-driven
  /// fit in turn is offered its pose moved towards the fit (all, half and a quarter of the way:
  /// the position linearly, the rotation by slerp) and each of those and its own pose turned
  /// upright; the one of highest posterior replaces the object's pose when it raises the
  /// posterior. A round that changes nothing ends it. The chain's best joint state holds each
  /// object where it happened to be when the joint maximum was reached (a draw about its
  /// conditional mode, not the mode); the polish moves each towards the mode while the scene
  /// graph it implies keeps or raises the prior (docs/scene-analysis.md, "Polishing the best
  /// state"). Deterministic; bounded by `deadline` and `cancel` like the chain. 0 (the library's
  /// default): off.
  std::uint32_t polish_rounds = 0;
  /// Tolerances for the knowledge-driven candidates; analyze_scene copies the prior's.
  EvidenceOptions evidence;
  /// When set and true, the chain stops before its next iteration (Ctrl-C); may be null.
  const std::atomic<bool>* cancel = nullptr;
  /// The chain stops before an iteration past this time. Default: no bound.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Returns the name of the first invalid field with a reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// One iteration of the chain.
struct DdmcmcStep {
  int object = -1;               ///< moved object index, -1 for a joint move
  bool pnp_best = false;         ///< the proposal was the PnP candidate
  bool hypothesis_jump = false;  ///< the move was a jump to a hypothesis (ddmcmc_moves.hpp)
  bool ray_snap = false;         ///< the move was a ray snap (ray_snap.hpp)
  double proposal_log_likelihood = 0;
  double proposal_log_prior = 0;
  double log_acceptance = 0;  ///< log of the MH ratio (before min(1, .))
  bool accepted = false;
  bool evidence_changed = false;  ///< the proposal's scene graph differs from the current one
  double log_likelihood = 0;      ///< of the chain state after this iteration
  double log_prior = 0;
  [[nodiscard]] double log_posterior() const { return log_likelihood + log_prior; }
};

/// A state of the chain.
struct DdmcmcState {
  std::vector<Pose> poses;  ///< table frame, one per object
  SceneEvidence evidence;
  double log_likelihood = 0;
  double log_prior = 0;
  std::string violation;  ///< hard rule broken when log_prior is -inf
  [[nodiscard]] double log_posterior() const { return log_likelihood + log_prior; }
};

struct DdmcmcResult {
  DdmcmcState initial;      ///< the measured poses
  DdmcmcState best;         ///< maximum posterior over the chain (the answer, paper eq. 2)
  DdmcmcState last;         ///< the chain's last state
  int best_iteration = -1;  ///< iteration where `best` was reached (-1: the initial state)
  std::vector<DdmcmcStep> steps;
  std::uint32_t accepted = 0;
  [[nodiscard]] double acceptance_rate() const {
    return steps.empty() ? 0.0 : static_cast<double>(accepted) / static_cast<double>(steps.size());
  }
  /// Iterations the chain was to run (iterations, or min_sweeps times the objects).
  std::uint32_t planned_iterations = 0;
  /// The chain stopped before planned_iterations (cancel or deadline): steps.size() were done.
  bool stopped_early = false;
  /// The convergence stop (stall_sweeps) ended the chain before planned_iterations.
  bool converged = false;
  bool cancelled = false;          ///< stopped by `cancel` (else by the deadline)
  std::uint32_t polish_moves = 0;  ///< object poses the polish changed (polish_rounds)
  double seconds = 0;              ///< whole chain
  double seconds_likelihood = 0;   ///< candidates and their weights
  double seconds_prior = 0;        ///< evidence and prior of the proposals
};

/// log of the MH ratio with the paper's Q terms. `log_w_candidates` are the log weights of all
/// candidates (the proposal among them at index `best`), `log_w_current` that of e_{t,0}.
/// Both Q terms share the denominator sum_i w(e_{t,i}) + w(e_{t,0}) (log-sum-exp).
/// Convention: a current state of posterior 0 accepts any proposal of non-zero posterior
/// (+inf); a proposal of posterior 0 is never accepted (-inf).
[[nodiscard]] double log_acceptance_ratio(double log_posterior_current,
                                          double log_posterior_proposal,
                                          std::span<const double> log_w_candidates,
                                          double log_w_current, std::size_t best);

/// log(sum exp(x)) over the values, -inf for none.
[[nodiscard]] double log_sum_exp(std::span<const double> values);

/// Runs the chain from the scene's poses. Throws std::invalid_argument for invalid options and
/// passes on PriorError.
DdmcmcResult run_ddmcmc(const Scene& scene, const Likelihood& likelihood, ScenePrior& prior,
                        const DdmcmcOptions& options);

}  // namespace ksmc::scene
