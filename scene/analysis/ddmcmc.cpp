#include "scene/analysis/ddmcmc.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "scene/analysis/ddmcmc_moves.hpp"
#include "scene/analysis/numeric.hpp"
#include "scene/analysis/pnp.hpp"
#include "scene/analysis/pose_delta.hpp"
#include "scene/analysis/pose_uncertainty.hpp"
#include "scene/analysis/ray_snap.hpp"
#include "scene/model/box.hpp"

namespace ksmc::scene {

using detail::kInf;
using detail::seconds_since;

namespace {

using Clock = std::chrono::steady_clock;

/// Gaussian noise on a pose: rotation by exp(omega), omega ~ N(0, sr^2 I) (axis-angle, table
/// frame, about the box centre), translation + N(0, st^2 I).
Pose perturb(const Pose& pose, double sr, double st, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d omega(sr * n01(rng), sr * n01(rng), sr * n01(rng));
  const Eigen::Vector3d dt(st * n01(rng), st * n01(rng), st * n01(rng));
  Pose out = pose;
  const double angle = omega.norm();
  if (angle > 0)
    out.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() * pose.linear();
  out.translation() += dt;
  return out;
}

Pose laplace_sample(const Pose& mode, const Eigen::Matrix<double, 6, 6>& L, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> z;
  for (int k = 0; k < 6; ++k) z(k) = n01(rng);
  return apply_pose_delta(mode, L * z);
}

/// The direction (table frame, unit, pointing up) in which the keypoints constrain an object's
/// position least, with its standard deviation: the top eigenvector of the translation block of
/// the Laplace covariance L L^T.
struct WeakDirection {
  Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();
  double sigma = 0;
};
WeakDirection weak_direction(const Eigen::Matrix<double, 6, 6>& L) {
  const Eigen::Matrix<double, 6, 6> cov = L * L.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov.bottomRightCorner<3, 3>());
  WeakDirection w;
  w.dir = eig.eigenvectors().col(2);
  if (w.dir.z() < 0) w.dir = -w.dir;
  w.sigma = std::sqrt(std::max(0.0, eig.eigenvalues()(2)));
  return w;
}

/// Lowest and highest z of a box in the table frame.
std::pair<double, double> z_range(const Pose& pose, const Eigen::Vector3d& half) {
  const double r = pose.linear().row(2).cwiseAbs().dot(half);
  return {pose.translation().z() - r, pose.translation().z() + r};
}

/// The knowledge-driven candidate (paper's DDMCMC with the rules' view of support): object i
/// slid along its weak direction until its lowest point rests on the table or on the top of a
/// box below whose footprint holds its centre; nullopt when that needs more than 3 sigma or the
/// weak direction is nearly horizontal.
std::optional<Pose> snap_to_support(const Scene& scene, std::span<const Pose> poses, std::size_t i,
                                    const WeakDirection& weak) {
  if (weak.sigma <= 0 || weak.dir.z() < 0.2) return std::nullopt;
  const Pose& p = poses[i];
  const double bottom = z_range(p, scene.objects[i].half_extents).first;
  double target = 0;  // the table top
  for (std::size_t j = 0; j < poses.size(); ++j) {
    if (j == i) continue;
    const auto [lo, hi] = z_range(poses[j], scene.objects[j].half_extents);
    (void)lo;
    const Eigen::Vector3d local = poses[j].inverse() * p.translation();
    const auto& h = scene.objects[j].half_extents;
    const bool over = std::abs(local.x()) <= h.x() && std::abs(local.y()) <= h.y();
    if (over && hi < p.translation().z() && hi > target) target = hi;
  }
  const double lambda = (target - bottom) / weak.dir.z();
  if (std::abs(lambda) > 3 * weak.sigma || lambda == 0) return std::nullopt;
  Pose out = p;
  out.translation() += lambda * weak.dir;
  return out;
}

/// True when body i + 1 (object i at `pose`) interpenetrates some other body.
bool intersects_any(const Scene& scene, const std::vector<Box>& bodies, std::size_t i,
                    const Pose& pose, const EvidenceOptions& ev) {
  const Box b = Box::from_pose(pose, scene.objects[i].half_extents);
  for (std::size_t k = 0; k < bodies.size(); ++k)
    if (k != i + 1 && classify_pair(bodies[k], b, ev, false).intersect) return true;
  return false;
}

/// Object i at `base` slid along its weak direction by the smallest shift (0.5 mm steps, both
/// signs, within 3 sigma) after which its box interpenetrates no other body; nullopt when `base`
/// interpenetrates nothing or no such shift exists.
std::optional<Pose> resolve_intersections(const Scene& scene, std::span<const Pose> poses,
                                          std::size_t i, const Pose& base,
                                          const WeakDirection& weak, const EvidenceOptions& ev) {
  if (weak.sigma <= 0) return std::nullopt;
  const std::vector<Box> bodies = scene_bodies(scene, poses);
  if (!intersects_any(scene, bodies, i, base, ev)) return std::nullopt;
  constexpr double kStep = 0.0005;
  const int steps = std::min(60, static_cast<int>(3 * weak.sigma / kStep));
  for (int k = 1; k <= steps; ++k)
    for (double sign : {1.0, -1.0}) {
      Pose p = base;
      p.translation() += sign * k * kStep * weak.dir;
      if (!intersects_any(scene, bodies, i, p, ev)) return p;
    }
  return std::nullopt;
}

/// The pose turned by the smallest rotation (about the box centre) that makes its box axis
/// closest to the table's z axis exactly vertical: the rules' stable(o) with the least change.
Pose upright(const Pose& p) {
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(p.linear()(2, k)) > std::abs(p.linear()(2, best))) best = k;
  Eigen::Vector3d axis = p.linear().col(best);
  if (axis.z() < 0) axis = -axis;
  Pose out = p;
  out.linear() =
      Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      p.linear();
  return out;
}

DdmcmcState make_state(std::vector<Pose> poses, double log_likelihood, PriorEvaluation&& prior) {
  DdmcmcState s;
  s.poses = std::move(poses);
  s.evidence = std::move(prior.evidence);
  s.log_likelihood = log_likelihood;
  s.log_prior = prior.log_prior;
  s.violation = std::move(prior.violation);
  return s;
}

/// Pose `a` moved the fraction f of the way to `b` (position linearly, rotation by slerp).
Pose towards(const Pose& a, const Pose& b, double f) {
  Pose out = Pose::Identity();
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  out.linear() = qa.slerp(f, qb).toRotationMatrix();
  out.translation() = a.translation() + f * (b.translation() - a.translation());
  return out;
}

/// True when Ctrl-C was pressed (DdmcmcOptions::cancel).
bool cancel_requested(const DdmcmcOptions& options) {
  return options.cancel != nullptr && options.cancel->load();
}

/// True when the chain (or the polish) must stop: cancelled, or `now` past the deadline.
bool stop_requested(const DdmcmcOptions& options, Clock::time_point now) {
  return cancel_requested(options) || now >= options.deadline;
}

/// DdmcmcOptions::polish_rounds on result.best.
void polish_best(const Scene& scene, const Likelihood& likelihood, ScenePrior& prior,
                 std::span<const std::optional<Pose>> fits, const DdmcmcOptions& options,
                 DdmcmcResult& result) {
  DdmcmcState& best = result.best;
  if (best.log_prior == -kInf) return;
  const std::size_t n_obj = scene.objects.size();
  std::vector<double> object_ll(n_obj);
  for (std::size_t i = 0; i < n_obj; ++i)
    object_ll[i] = likelihood.object_log_likelihood(i, best.poses[i]);
  auto stop = [&] { return stop_requested(options, Clock::now()); };
  for (std::uint32_t round = 0; round < options.polish_rounds; ++round) {
    bool changed = false;
    for (std::size_t i = 0; i < n_obj && !stop(); ++i) {
      if (!fits[i]) continue;
      const Pose base = best.poses[i];
      std::vector<Pose> candidates{upright(base)};
      for (double f : {1.0, 0.5, 0.25}) {
        candidates.push_back(towards(base, *fits[i], f));
        candidates.push_back(upright(candidates.back()));
      }
      std::optional<DdmcmcState> winner;
      double winner_ll = 0;
      for (const Pose& c : candidates) {
        const double ll = likelihood.object_log_likelihood(i, c);
        if (ll == -kInf) continue;
        std::vector<Pose> poses = best.poses;
        poses[i] = c;
        PriorEvaluation pe = prior.evaluate(poses);
        const double total = best.log_likelihood - object_ll[i] + ll;
        const double bar = winner ? winner->log_posterior() : best.log_posterior();
        if (total + pe.log_prior > bar + 1e-9) {
          winner = make_state(std::move(poses), total, std::move(pe));
          winner_ll = ll;
        }
      }
      if (!winner) continue;
      best = std::move(*winner);
      object_ll[i] = winner_ll;
      ++result.polish_moves;
      changed = true;
    }
    if (!changed || stop()) break;
  }
}

}  // namespace

std::string DdmcmcOptions::validate() const {
  if (candidates < 1) return "candidates: must be at least 1";
  if (!(noise_scale > 0) || !std::isfinite(noise_scale))
    return "noise_scale: must be a positive number";
  if (!(pnp_rate >= 0 && pnp_rate <= 1)) return "pnp_rate: must be in [0, 1]";
  if (!(data_driven_fraction >= 0 && data_driven_fraction <= 1))
    return "data_driven_fraction: must be in [0, 1]";
  if (!(hypothesis_rate >= 0 && hypothesis_rate <= 1)) return "hypothesis_rate: must be in [0, 1]";
  if (!(snap_rate >= 0 && snap_rate <= 1)) return "snap_rate: must be in [0, 1]";
  if (!(snap_sigma_m > 0) || !std::isfinite(snap_sigma_m))
    return "snap_sigma_m: must be a positive number";
  if (!(snap_weight > 0 && snap_weight <= 1)) return "snap_weight: must be in (0, 1]";
  return {};
}

double log_sum_exp(std::span<const double> values) {
  double m = -kInf;
  for (double v : values) m = std::max(m, v);
  if (m == -kInf) return -kInf;
  if (m == kInf) return kInf;
  double s = 0;
  for (double v : values) s += std::exp(v - m);
  return m + std::log(s);
}

double log_acceptance_ratio(double log_posterior_current, double log_posterior_proposal,
                            std::span<const double> log_w_candidates, double log_w_current,
                            std::size_t best) {
  if (log_posterior_proposal == -kInf) return -kInf;
  if (log_posterior_current == -kInf) return kInf;
  std::vector<double> all(log_w_candidates.begin(), log_w_candidates.end());
  all.push_back(log_w_current);
  const double log_denominator = log_sum_exp(all);
  const double log_q_forward = log_w_candidates[best] - log_denominator;  // Q(M_{t+1}|M_t)
  const double log_q_backward = log_w_current - log_denominator;          // Q(M_t|M_{t+1})
  return (log_posterior_proposal + log_q_backward) - (log_posterior_current + log_q_forward);
}

DdmcmcResult run_ddmcmc(const Scene& scene, const Likelihood& likelihood, ScenePrior& prior,
                        const DdmcmcOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("ddmcmc: " + e);
  const auto t_start = Clock::now();
  const std::size_t n_obj = scene.objects.size();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  DdmcmcResult result;

  std::vector<Pose> poses;
  for (const auto& o : scene.objects) poses.push_back(o.pose_table);
  std::vector<double> object_ll(n_obj);
  for (std::size_t i = 0; i < n_obj; ++i)
    object_ll[i] = likelihood.object_log_likelihood(i, poses[i]);
  double total_ll = 0;
  for (double v : object_ll) total_ll += v;
  {
    auto t0 = Clock::now();
    PriorEvaluation pe = prior.evaluate(poses);
    result.seconds_prior += seconds_since(t0);
    result.initial = make_state(poses, total_ll, std::move(pe));
  }
  DdmcmcState current = result.initial;
  result.best = current;
  std::string current_key = evidence_key(current.evidence);

  // The data-driven candidates do not depend on the chain state: fit them once.
  std::vector<std::optional<Pose>> pnp(n_obj);
  std::vector<std::optional<Eigen::Matrix<double, 6, 6>>> laplace(n_obj);
  std::vector<WeakDirection> weak(n_obj);
  if (options.pnp_candidate)
    for (std::size_t i = 0; i < n_obj; ++i) {
      pnp[i] = pnp_pose(scene, likelihood, i, scene.objects[i].pose_table);
      if (pnp[i] && options.data_driven_fraction > 0)
        laplace[i] = laplace_factor(likelihood, i, *pnp[i]);
      if (laplace[i]) weak[i] = weak_direction(*laplace[i]);
    }
  const HypothesisJumps jumps(scene, likelihood, options.noise_scale);
  std::optional<RaySnaps> snaps;
  if (options.snap_rate > 0) {
    // Centred on each object's data-driven fit with its Laplace sigma along the ray; objects
    // without a fit on their estimate with the proposal sigma.
    std::vector<Pose> fits;
    std::vector<Eigen::Matrix3d> cov;
    for (std::size_t i = 0; i < n_obj; ++i) {
      const auto& o = scene.objects[i];
      std::optional<Eigen::Matrix<double, 6, 6>> L = laplace[i];
      if (pnp[i] && !L) L = laplace_factor(likelihood, i, *pnp[i]);
      fits.push_back(pnp[i] && L ? *pnp[i] : o.pose_table);
      cov.push_back(L ? Eigen::Matrix3d((*L * L->transpose()).bottomRightCorner<3, 3>())
                      : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * o.proposal.trans_m *
                                        o.proposal.trans_m));
    }
    snaps.emplace(scene, fits, cov, options.snap_sigma_m, options.snap_weight);
  }
  const auto n_data_driven =
      static_cast<std::uint32_t>(std::lround(options.data_driven_fraction * options.candidates));

  std::vector<std::vector<Pose>> cand_poses;
  std::vector<double> log_w;
  std::vector<double> cand_object_ll;
  const bool per_object = options.moves == MoveMode::PerObject;
  result.planned_iterations = options.iterations;
  if (per_object)
    result.planned_iterations = static_cast<std::uint32_t>(
        std::max<std::uint64_t>(options.iterations, std::uint64_t{options.min_sweeps} * n_obj));
  std::uint32_t last_improvement = 0;  // iteration after which the best state last changed
  for (std::uint32_t t = 0; t < result.planned_iterations && n_obj > 0; ++t) {
    // The convergence stop, at the end of a sweep.
    if (per_object && options.stall_sweeps > 0 && t >= 2 * n_obj && t % n_obj == 0 &&
        t - last_improvement >= std::uint64_t{options.stall_sweeps} * n_obj) {
      result.converged = true;
      break;
    }
    auto t0 = Clock::now();
    if (stop_requested(options, t0)) {
      result.stopped_early = true;
      result.cancelled = cancel_requested(options);
      break;
    }
    DdmcmcStep step;
    cand_poses.clear();
    log_w.clear();
    cand_object_ll.clear();
    std::size_t pnp_index = std::numeric_limits<std::size_t>::max();
    // Drawn every iteration so the random stream does not depend on the options' effect.
    const double u_pnp = uniform(rng);
    const bool first_sweep = options.moves == MoveMode::PerObject ? t < n_obj : t == 0;
    const bool offer_pnp = first_sweep || u_pnp < options.pnp_rate;
    // A data-driven jump to a hypothesis (ddmcmc_moves.hpp); log q(current) - log q(proposal).
    double jump_log_q_ratio = 0;
    const bool jump = options.moves == MoveMode::PerObject && jumps.has(t % n_obj) &&
                      uniform(rng) < options.hypothesis_rate;
    std::optional<RaySnapProposal> snap;
    if (!jump && snaps && snaps->has(t % n_obj) && uniform(rng) < options.snap_rate)
      snap = snaps->propose(current.poses, t % n_obj, rng);
    if (jump) {
      const std::size_t i = t % n_obj;
      step.object = static_cast<int>(i);
      step.hypothesis_jump = true;
      std::vector<Pose> c = current.poses;
      c[i] = jumps.propose(i, rng);
      jump_log_q_ratio = jumps.log_density(i, current.poses[i]) - jumps.log_density(i, c[i]);
      const double ll = likelihood.object_log_likelihood(i, c[i]);
      cand_object_ll.push_back(ll);
      log_w.push_back(total_ll - object_ll[i] + ll);
      cand_poses.push_back(std::move(c));
    } else if (snap) {
      const std::size_t i = t % n_obj;
      step.object = static_cast<int>(i);
      step.ray_snap = true;
      std::vector<Pose> c = current.poses;
      c[i] = snap->pose;
      jump_log_q_ratio = snap->log_q_ratio;
      const double ll = likelihood.object_log_likelihood(i, c[i]);
      cand_object_ll.push_back(ll);
      log_w.push_back(total_ll - object_ll[i] + ll);
      cand_poses.push_back(std::move(c));
    } else if (options.moves == MoveMode::PerObject) {
      const std::size_t i = t % n_obj;
      step.object = static_cast<int>(i);
      const auto& sig = scene.objects[i].proposal;
      const double rest = total_ll - object_ll[i];
      for (std::uint32_t k = 0; k < options.candidates; ++k) {
        std::vector<Pose> c = current.poses;
        if (laplace[i] && k < n_data_driven)
          c[i] = laplace_sample(*pnp[i], *laplace[i], rng);
        else
          c[i] = perturb(current.poses[i], options.noise_scale * sig.rot_rad,
                         options.noise_scale * sig.trans_m, rng);
        const double ll = likelihood.object_log_likelihood(i, c[i]);
        cand_object_ll.push_back(ll);
        log_w.push_back(rest + ll);
        cand_poses.push_back(std::move(c));
      }
      if (pnp[i] && offer_pnp) {
        std::vector<Pose> c = current.poses;
        c[i] = *pnp[i];
        const double ll = likelihood.object_log_likelihood(i, c[i]);
        pnp_index = log_w.size();
        cand_object_ll.push_back(ll);
        log_w.push_back(rest + ll);
        cand_poses.push_back(std::move(c));
      }
      if (options.snap_candidate && laplace[i]) {
        // The current pose and the PnP fit, each as it is and turned upright, slid along the
        // weak direction onto their support (upright ones also unslid when no support is near).
        std::vector<Pose> others = current.poses;
        for (const Pose* base : {&current.poses[i], &*pnp[i]}) {
          if (options.resolve_candidate)
            if (auto r = resolve_intersections(scene, current.poses, i, *base, weak[i],
                                               options.evidence)) {
              std::vector<Pose> c = current.poses;
              c[i] = *r;
              const double ll = likelihood.object_log_likelihood(i, c[i]);
              cand_object_ll.push_back(ll);
              log_w.push_back(rest + ll);
              cand_poses.push_back(std::move(c));
            }
          for (bool turn : {false, true}) {
            others[i] = turn ? upright(*base) : *base;
            std::optional<Pose> cand = snap_to_support(scene, others, i, weak[i]);
            if (!cand && turn) cand = others[i];
            if (!cand) continue;
            std::vector<Pose> c = current.poses;
            c[i] = *cand;
            const double ll = likelihood.object_log_likelihood(i, c[i]);
            cand_object_ll.push_back(ll);
            log_w.push_back(rest + ll);
            cand_poses.push_back(std::move(c));
          }
        }
      }
    } else {
      for (std::uint32_t k = 0; k < options.candidates; ++k) {
        std::vector<Pose> c(n_obj);
        for (std::size_t i = 0; i < n_obj; ++i) {
          const auto& sig = scene.objects[i].proposal;
          if (laplace[i] && k < n_data_driven)
            c[i] = laplace_sample(*pnp[i], *laplace[i], rng);
          else
            c[i] = perturb(current.poses[i], options.noise_scale * sig.rot_rad,
                           options.noise_scale * sig.trans_m, rng);
        }
        log_w.push_back(likelihood.log_likelihood(c));
        cand_poses.push_back(std::move(c));
      }
      bool any_pnp = false;
      std::vector<Pose> c = current.poses;
      for (std::size_t i = 0; i < n_obj; ++i)
        if (pnp[i] && offer_pnp) c[i] = *pnp[i], any_pnp = true;
      if (any_pnp) {
        pnp_index = log_w.size();
        log_w.push_back(likelihood.log_likelihood(c));
        cand_poses.push_back(std::move(c));
      }
    }
    result.seconds_likelihood += seconds_since(t0);
    // Posterior weights: each candidate's likelihood plus the prior of its scene graph (the
    // prior caches by evidence, so the candidates of one move mostly share a few evaluations).
    std::vector<PriorEvaluation> cand_prior;
    const std::vector<double> cand_ll = log_w;  // total log-likelihood of each candidate
    if (options.posterior_weights && !step.hypothesis_jump && !step.ray_snap) {
      t0 = Clock::now();
      cand_prior.reserve(cand_poses.size());
      for (std::size_t k = 0; k < cand_poses.size(); ++k) {
        cand_prior.push_back(prior.evaluate(cand_poses[k]));
        log_w[k] += cand_prior.back().log_prior;
      }
      result.seconds_prior += seconds_since(t0);
    }
    const auto best =
        static_cast<std::size_t>(std::max_element(log_w.begin(), log_w.end()) - log_w.begin());
    step.pnp_best = best == pnp_index;

    t0 = Clock::now();
    PriorEvaluation pe =
        cand_prior.empty() ? prior.evaluate(cand_poses[best]) : std::move(cand_prior[best]);
    result.seconds_prior += seconds_since(t0);
    // The candidate's likelihood (log_w holds the posterior under posterior weights).
    const double proposal_ll = cand_ll[best];
    step.proposal_log_likelihood = proposal_ll;
    step.proposal_log_prior = pe.log_prior;
    const std::string key = evidence_key(pe.evidence);
    step.evidence_changed = key != current_key;
    step.log_acceptance =
        step.hypothesis_jump || step.ray_snap
            ? jump_log_acceptance(current.log_posterior(), proposal_ll + pe.log_prior, 0.0,
                                  -jump_log_q_ratio)
            : log_acceptance_ratio(
                  current.log_posterior(), proposal_ll + pe.log_prior, log_w,
                  cand_prior.empty() ? current.log_likelihood : current.log_posterior(), best);
    // Always draw u so the random stream does not depend on the outcome of earlier steps.
    const double u = uniform(rng);
    step.accepted = step.log_acceptance >= 0 || std::log(u) < step.log_acceptance;
    if (step.accepted) {
      ++result.accepted;
      if (options.moves == MoveMode::PerObject) {
        object_ll[static_cast<std::size_t>(step.object)] = cand_object_ll[best];
        total_ll = proposal_ll;
      } else {
        for (std::size_t i = 0; i < n_obj; ++i)
          object_ll[i] = likelihood.object_log_likelihood(i, cand_poses[best][i]);
        total_ll = proposal_ll;
      }
      current = make_state(std::move(cand_poses[best]), total_ll, std::move(pe));
      current_key = key;
      if (current.log_posterior() > result.best.log_posterior()) {
        result.best = current;
        result.best_iteration = static_cast<int>(t);
        last_improvement = t + 1;
      }
    }
    step.log_likelihood = current.log_likelihood;
    step.log_prior = current.log_prior;
    result.steps.push_back(step);
  }
  result.last = current;
  if (options.polish_rounds > 0 && !result.cancelled) {
    const auto t0 = Clock::now();
    polish_best(scene, likelihood, prior, pnp, options, result);
    result.seconds_prior += seconds_since(t0);
  }
  result.seconds = seconds_since(t_start);
  return result;
}

}  // namespace ksmc::scene
