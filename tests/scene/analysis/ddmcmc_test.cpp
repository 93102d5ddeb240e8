#include "scene/analysis/ddmcmc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A prior that knows one rule: a box must not sink into the table. Each sunk box (bottom more
/// than 1 mm below z = 0) costs `penalty` in log prior (or makes the prior zero when hard); the
/// evidence marks sunk boxes in `hover` so scene graphs differ.
class FakePrior : public ScenePrior {
 public:
  FakePrior(const Scene& scene, double penalty, bool hard = false)
      : scene_(scene), penalty_(penalty), hard_(hard) {}
  PriorEvaluation evaluate(std::span<const Pose> poses) override {
    ++calls;
    PriorEvaluation out;
    const std::size_t n = poses.size() + 1;
    out.evidence.num_bodies = n;
    out.evidence.stable.assign(n, 1);
    out.evidence.hover.assign(n, 0);
    out.evidence.contact.assign(n * n, 0);
    out.evidence.intersect.assign(n * n, 0);
    out.evidence.higher.assign(n * n, 0);
    int sunk = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto& h = scene_.objects[i].half_extents;
      const Eigen::Matrix3d R = poses[i].linear();
      const double bottom = poses[i].translation().z() - (R.row(2).cwiseAbs() * h);
      if (bottom < -0.001) {
        out.evidence.hover[i + 1] = 1;
        ++sunk;
      }
    }
    out.log_prior = hard_ && sunk > 0 ? -kInf : -penalty_ * sunk;
    if (sunk > 0 && hard_) out.violation = "a box sinks into the table";
    return out;
  }
  int calls = 0;

 private:
  const Scene& scene_;
  double penalty_;
  bool hard_;
};

TEST(Ddmcmc, AcceptanceRatioByHand) {
  const std::vector<double> log_w = {-10.0, -12.0, -11.0};
  const double log_w0 = -9.0;
  const double post0 = log_w0 + -2.0, post1 = log_w[0] + -1.0;
  const double denom =
      std::log(std::exp(-10.0) + std::exp(-12.0) + std::exp(-11.0) + std::exp(-9.0));
  const double q_fwd = std::exp(-10.0 - denom), q_bwd = std::exp(-9.0 - denom);
  const double ratio = std::exp(post1) * q_bwd / (std::exp(post0) * q_fwd);
  EXPECT_NEAR(log_acceptance_ratio(post0, post1, log_w, log_w0, 0), std::log(ratio), 1e-12);
  // With w = likelihood the likelihoods cancel: the ratio is the prior ratio e^1.
  EXPECT_NEAR(std::log(ratio), 1.0, 1e-12);
  // Values far below double range stay exact in log space.
  const std::vector<double> tiny = {-5000.0, -5003.0};
  EXPECT_NEAR(log_acceptance_ratio(-5001.0 - 4, -5000.0 - 3, tiny, -5001.0, 0),
              (-5003.0 + -5001.0) - (-5005.0 + -5000.0), 1e-9);
  EXPECT_EQ(log_acceptance_ratio(-1, -kInf, log_w, log_w0, 0), -kInf);
  EXPECT_EQ(log_acceptance_ratio(-kInf, -3, log_w, log_w0, 0), kInf);
}

TEST(Ddmcmc, LogSumExp) {
  const std::vector<double> v = {-1000.0, -1000.0};
  EXPECT_NEAR(log_sum_exp(v), -1000.0 + std::log(2.0), 1e-12);
  EXPECT_EQ(log_sum_exp(std::vector<double>{}), -kInf);
  EXPECT_EQ(log_sum_exp(std::vector<double>{-kInf, -kInf}), -kInf);
}

TEST(Ddmcmc, StepsFollowThePaperRatio) {
  Scene s = testing::fig1_like_scene(20);
  testing::perturb_poses(s, 0.035, 0.004, 11);
  const Likelihood lik(s);
  FakePrior prior(s, 3.0);
  DdmcmcOptions opt;
  opt.iterations = 30;
  opt.min_sweeps = 0;  // exactly 30 iterations
  const DdmcmcResult r = run_ddmcmc(s, lik, prior, opt);
  ASSERT_EQ(r.steps.size(), 30u);
  double prev_prior = r.initial.log_prior;
  std::uint32_t accepted = 0;
  for (const auto& st : r.steps) {
    // Paper Q terms with weight = likelihood: log ratio = log prior(M_{t+1}) - log prior(M_t).
    EXPECT_NEAR(st.log_acceptance, st.proposal_log_prior - prev_prior, 1e-9);
    if (st.log_acceptance >= 0) EXPECT_TRUE(st.accepted);
    if (st.accepted) ++accepted;
    prev_prior = st.log_prior;
  }
  EXPECT_EQ(accepted, r.accepted);
  EXPECT_EQ(prior.calls, 31);  // the initial state and one proposal per iteration
}

TEST(Ddmcmc, RaisesTheLikelihoodOfAPerturbedScene) {
  Scene s = testing::fig1_like_scene(40);
  std::vector<Pose> truth;
  for (const auto& o : s.objects) truth.push_back(o.pose_table);
  testing::perturb_poses(s, 2.0 * std::numbers::pi / 180.0, 0.004, 5);
  const Likelihood lik(s);
  const double truth_ll = lik.log_likelihood(truth);
  FakePrior prior(s, 3.0);
  for (bool pnp : {true, false}) {
    DdmcmcOptions opt;
    opt.pnp_candidate = pnp;
    opt.iterations = 240;
    const DdmcmcResult r = run_ddmcmc(s, lik, prior, opt);
    // The perturbation costs about 940 in log likelihood; the chain gets back to the level of
    // the true poses (the maximum lies a little above it: the fit absorbs keypoint noise).
    EXPECT_LT(r.initial.log_likelihood, truth_ll - 500);
    // Gaussian noise alone (sigma 5 mm, best of 20) gets most of the way, the PnP candidate all.
    if (pnp)
      EXPECT_GT(r.best.log_likelihood, truth_ll - 5.0);
    else
      EXPECT_GT(r.best.log_likelihood, r.initial.log_likelihood + 500);
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      EXPECT_LT(lik.rms_reprojection_px(i, r.best.poses[i]), pnp ? 1.6 : 3.0) << i;
  }
}

TEST(Ddmcmc, RepairsASunkBoxWithoutKeypointsThroughThePrior) {
  // No keypoints: the pose prior (sigma 4 mm) holds the box near its measured pose, sunk 3 mm;
  // a hard rule against sinking makes the chain lift it.
  Scene s = testing::fig1_like_scene(0);
  s.objects.resize(1);
  s.objects[0].pose_table.translation().z() -= 0.003;
  const Likelihood lik(s);
  FakePrior prior(s, 0.0, /*hard=*/true);
  DdmcmcOptions opt;
  opt.iterations = 50;
  const DdmcmcResult r = run_ddmcmc(s, lik, prior, opt);
  EXPECT_EQ(r.initial.log_prior, -kInf);
  EXPECT_FALSE(r.initial.violation.empty());
  EXPECT_GT(r.best.log_prior, -kInf);
  EXPECT_EQ(r.best.evidence.hover[1], 0);
  for (const auto& st : r.steps)
    if (st.proposal_log_prior == -kInf) EXPECT_FALSE(st.accepted);
}

TEST(Ddmcmc, ReproducibleForASeed) {
  Scene s = testing::fig1_like_scene(15);
  testing::perturb_poses(s, 0.03, 0.004, 2);
  const Likelihood lik(s);
  auto run = [&](std::uint64_t seed, MoveMode moves) {
    FakePrior prior(s, 2.0);
    DdmcmcOptions opt;
    opt.pnp_candidate = false;
    opt.iterations = 25;
    opt.seed = seed;
    opt.moves = moves;
    return run_ddmcmc(s, lik, prior, opt);
  };
  for (MoveMode m : {MoveMode::PerObject, MoveMode::Joint}) {
    const auto a = run(9, m), b = run(9, m), c = run(10, m);
    ASSERT_EQ(a.steps.size(), b.steps.size());
    for (std::size_t t = 0; t < a.steps.size(); ++t) {
      EXPECT_EQ(a.steps[t].accepted, b.steps[t].accepted);
      EXPECT_EQ(a.steps[t].log_likelihood, b.steps[t].log_likelihood);
    }
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      EXPECT_TRUE(a.last.poses[i].isApprox(b.last.poses[i], 0.0));
    bool differs = false;
    for (std::size_t t = 0; t < a.steps.size(); ++t)
      differs |= a.steps[t].proposal_log_likelihood != c.steps[t].proposal_log_likelihood;
    EXPECT_TRUE(differs);
  }
}

// The polish of the best state (polish_rounds): after a short chain whose best state is far from
// the data-driven fits, it raises the posterior, keeps the chain itself as it was, and is
// deterministic; its states are consistent (likelihood and prior of their poses).
TEST(Ddmcmc, ThePolishRaisesTheBestStatesPosterior) {
  Scene s = testing::fig1_like_scene(15);
  testing::perturb_poses(s, 0.03, 0.004, 2);
  const Likelihood lik(s);
  auto run = [&](std::uint32_t rounds) {
    FakePrior prior(s, 2.0);
    DdmcmcOptions opt;
    opt.iterations = 2;
    opt.min_sweeps = 0;
    opt.polish_rounds = rounds;
    return run_ddmcmc(s, lik, prior, opt);
  };
  const DdmcmcResult plain = run(0), polished = run(2), again = run(2);
  EXPECT_EQ(plain.polish_moves, 0u);
  EXPECT_GT(polished.polish_moves, 0u);
  EXPECT_GT(polished.best.log_posterior(), plain.best.log_posterior() + 1.0);
  // The chain is the same; only the best state moved.
  ASSERT_EQ(plain.steps.size(), polished.steps.size());
  for (std::size_t t = 0; t < plain.steps.size(); ++t)
    EXPECT_EQ(plain.steps[t].log_likelihood, polished.steps[t].log_likelihood);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_TRUE(plain.last.poses[i].isApprox(polished.last.poses[i], 0.0));
    EXPECT_TRUE(polished.best.poses[i].isApprox(again.best.poses[i], 0.0));
  }
  EXPECT_NEAR(polished.best.log_likelihood, lik.log_likelihood(polished.best.poses), 1e-6);
  FakePrior check(s, 2.0);
  EXPECT_EQ(polished.best.log_prior, check.evaluate(polished.best.poses).log_prior);
}

// Loop control (issue #14): per-object chains run at least min_sweeps sweeps; the convergence
// stop ends a chain whose best state stays put, at the end of a sweep.
TEST(Ddmcmc, SweepsScaleWithTheObjectsAndTheChainStopsWhenConverged) {
  Scene s = testing::fig1_like_scene(15);
  testing::perturb_poses(s, 0.03, 0.004, 2);
  const Likelihood lik(s);
  const std::size_t n = s.objects.size();
  DdmcmcOptions opt;
  opt.pnp_candidate = false;
  opt.iterations = 5;
  opt.min_sweeps = 3;
  FakePrior prior(s, 2.0);
  const auto scaled = run_ddmcmc(s, lik, prior, opt);
  EXPECT_EQ(scaled.planned_iterations, 3 * n);
  EXPECT_EQ(scaled.steps.size(), 3 * n);
  EXPECT_FALSE(scaled.converged);
  opt.min_sweeps = 0;
  EXPECT_EQ(run_ddmcmc(s, lik, prior, opt).steps.size(), 5u);
  opt.moves = MoveMode::Joint;
  opt.min_sweeps = 3;
  EXPECT_EQ(run_ddmcmc(s, lik, prior, opt).steps.size(), 5u);  // sweeps count per-object moves
  opt.moves = MoveMode::PerObject;
  opt.iterations = 2000;
  opt.stall_sweeps = 2;
  const auto stopped = run_ddmcmc(s, lik, prior, opt);
  EXPECT_TRUE(stopped.converged);
  EXPECT_LT(stopped.steps.size(), 2000u);
  EXPECT_EQ(stopped.steps.size() % n, 0u);
  EXPECT_GE(stopped.steps.size(), static_cast<std::size_t>(stopped.best_iteration + 1 + 2 * n));
}

TEST(Ddmcmc, JointMovesImproveToo) {
  Scene s = testing::fig1_like_scene(20);
  testing::perturb_poses(s, 0.035, 0.004, 8);
  const Likelihood lik(s);
  FakePrior prior(s, 2.0);
  DdmcmcOptions opt;
  opt.moves = MoveMode::Joint;
  opt.iterations = 10;
  const auto r = run_ddmcmc(s, lik, prior, opt);
  EXPECT_EQ(r.steps.front().object, -1);
  EXPECT_GT(r.best.log_likelihood, r.initial.log_likelihood);
}

TEST(Ddmcmc, ValidatesOptions) {
  DdmcmcOptions opt;
  EXPECT_EQ(opt.validate(), "");
  opt.candidates = 0;
  EXPECT_EQ(opt.validate(), "candidates: must be at least 1");
  opt.candidates = 5;
  opt.noise_scale = -1;
  EXPECT_EQ(opt.validate(), "noise_scale: must be a positive number");
  Scene s = testing::fig1_like_scene(5);
  const Likelihood lik(s);
  FakePrior prior(s, 1.0);
  EXPECT_THROW(run_ddmcmc(s, lik, prior, opt), std::invalid_argument);
}

}  // namespace
}  // namespace ksmc::scene
