#include "scene/analysis/ray_snap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "scene/analysis/ddmcmc.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

/// The camera's centre in the table frame (test_table: camera = sensor).
Eigen::Vector3d eye(const Scene& s) { return s.table.T_sensor_table.inverse().translation(); }

/// Box 1 (a 6 cm cube) on the table, box 2 (4 cm cube) estimated `lift` above resting on it.
Scene stack_scene(double lift) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(1);
  testing::add_object(s, "1", {0.03, 0.03, 0.03}, testing::make_pose({0, 0, 0.03}), 0, 0, rng);
  testing::add_object(s, "2", {0.02, 0.02, 0.02}, testing::make_pose({0.005, 0, 0.08 + lift}), 0, 0,
                      rng);
  return s;
}

std::vector<Pose> estimates(const Scene& s) {
  std::vector<Pose> p;
  for (const auto& o : s.objects) p.push_back(o.pose_table);
  return p;
}

RaySnaps snaps_for(const Scene& s, double sigma, double weight = 0.5) {
  const std::vector<Eigen::Matrix3d> cov(s.objects.size(),
                                         Eigen::Matrix3d::Identity() * 0.004 * 0.004);
  return RaySnaps(s, estimates(s), cov, sigma, weight);
}

TEST(RaySnap, RestsOnTheFirstSurfaceAlongTheLineOfSight) {
  const Scene s = stack_scene(0.006);  // 2 hovers 6 mm above 1
  const RaySnaps snaps = snaps_for(s, 0.001);
  const std::vector<Pose> poses = estimates(s);
  const Eigen::Vector3d v = snaps.line_of_sight(1);
  EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  EXPECT_NEAR(v.dot((poses[1].translation() - eye(s)).normalized()), 1.0, 1e-12);
  const std::optional<double> rest = snaps.rest_lambda(poses, 1);
  ASSERT_TRUE(rest);
  // At the rest position the centre is on the ray and the bottom on 1's top (z = 0.06).
  const Eigen::Vector3d at = eye(s) + *rest * v;
  EXPECT_NEAR(at.z(), 0.08, 1e-9);
  const double now = v.dot(poses[1].translation() - eye(s));
  EXPECT_NEAR(*rest - now, -0.006 / v.z(), 1e-9);  // 6 mm down is 6 mm / -v_z along the ray
  // Box 1 rests on the table (its own bottom at z = 0: lambda_rest is its lambda).
  const std::optional<double> rest1 = snaps.rest_lambda(poses, 0);
  ASSERT_TRUE(rest1);
  EXPECT_NEAR(*rest1, snaps.line_of_sight(0).dot(poses[0].translation() - eye(s)), 1e-9);
}

TEST(RaySnap, NothingInReachOrNoCamera) {
  // 4 cm above its support with a 4 mm sigma: out of reach (5 sigma along the ray).
  const Scene far = stack_scene(0.04);
  EXPECT_FALSE(snaps_for(far, 0.001).rest_lambda(estimates(far), 1));
  std::mt19937_64 rng(1);
  EXPECT_FALSE(snaps_for(far, 0.001).propose(estimates(far), 1, rng));
  Scene blind = stack_scene(0.006);
  blind.has_camera = false;
  EXPECT_FALSE(snaps_for(blind, 0.001).has(1));
}

TEST(RaySnap, ProposalMovesAlongTheRayWithItsDensityRatio) {
  const Scene s = stack_scene(0.006);
  const RaySnaps snaps = snaps_for(s, 0.001, 0.7);
  const std::vector<Pose> poses = estimates(s);
  const Eigen::Vector3d v = snaps.line_of_sight(1);
  const double now = v.dot(poses[1].translation() - eye(s));
  std::mt19937_64 rng(3);
  int near_rest = 0;
  for (int k = 0; k < 200; ++k) {
    const std::optional<RaySnapProposal> p = snaps.propose(poses, 1, rng);
    ASSERT_TRUE(p);
    const Eigen::Vector3d d = p->pose.translation() - poses[1].translation();
    EXPECT_NEAR((d - d.dot(v) * v).norm(), 0.0, 1e-12);  // along the ray only
    EXPECT_TRUE(p->pose.linear().isApprox(poses[1].linear()));
    const double lambda = now + d.dot(v);
    EXPECT_NEAR(
        p->log_q_ratio,
        snaps.log_density(1, now, p->rest_lambda) - snaps.log_density(1, lambda, p->rest_lambda),
        1e-12);
    if (std::abs(lambda - p->rest_lambda) < 0.003) ++near_rest;
  }
  // w = 0.7 of the draws within 3 sigma of the rest position (plus a few of the fit's).
  EXPECT_GT(near_rest, 120);
  EXPECT_LT(near_rest, 175);
  // The mixture density by hand.
  const double rest = *snaps.rest_lambda(poses, 1);
  const double x = rest + 0.0005;
  const double want = std::log(0.7 / (0.001 * std::sqrt(2 * std::numbers::pi)) * std::exp(-0.125) +
                               0.3 / (0.004 * std::sqrt(2 * std::numbers::pi)) *
                                   std::exp(-0.5 * std::pow((x - now) / 0.004, 2)));
  EXPECT_NEAR(snaps.log_density(1, x, rest), want, 1e-9);
}

TEST(RaySnap, MetropolisHastingsWithTheSnapSamplesTheTarget) {
  // The move alone as an MH kernel on lambda, target N(mu, tau^2): the proposal ratio must make
  // the chain's mean and variance those of the target (exactness of the MH correction).
  const Scene s = stack_scene(0.006);
  const RaySnaps snaps = snaps_for(s, 0.002, 0.5);
  std::vector<Pose> poses = estimates(s);
  const Eigen::Vector3d v = snaps.line_of_sight(1);
  const double start = v.dot(poses[1].translation() - eye(s));
  const double mu = start - 0.003, tau = 0.003;
  auto log_target = [&](double l) { return -0.5 * std::pow((l - mu) / tau, 2); };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double lambda = start, sum = 0, sum2 = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const std::optional<RaySnapProposal> p = snaps.propose(poses, 1, rng);
    ASSERT_TRUE(p);
    const double next = v.dot(p->pose.translation() - eye(s));
    const double a = log_target(next) - log_target(lambda) + p->log_q_ratio;
    if (std::log(u(rng)) < a) {
      lambda = next;
      poses[1] = p->pose;
    }
    sum += lambda;
    sum2 += lambda * lambda;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, mu, 0.0003);             // 0.1 tau
  EXPECT_NEAR(std::sqrt(var), tau, 0.0003);  // 10 %
}

TEST(RaySnap, ChainTakesSnapsOnlyWhenAsked) {
  Scene s = testing::fig1_like_scene(14);
  const Likelihood lik(s);
  class NoPrior : public ScenePrior {
   public:
    PriorEvaluation evaluate(std::span<const Pose> poses) override {
      PriorEvaluation out;
      out.evidence.num_bodies = poses.size() + 1;
      return out;
    }
  } prior;
  DdmcmcOptions opt;
  opt.iterations = 60;
  DdmcmcResult r = run_ddmcmc(s, lik, prior, opt);
  for (const auto& st : r.steps) EXPECT_FALSE(st.ray_snap);
  opt.snap_rate = 0.5;
  r = run_ddmcmc(s, lik, prior, opt);
  int snaps = 0;
  for (const auto& st : r.steps) snaps += st.ray_snap ? 1 : 0;
  EXPECT_GT(snaps, 5);
  opt.snap_rate = 1.5;
  EXPECT_EQ(opt.validate(), "snap_rate: must be in [0, 1]");
  opt.snap_rate = 0.2;
  opt.snap_sigma_m = 0;
  EXPECT_EQ(opt.validate(), "snap_sigma_m: must be a positive number");
}

}  // namespace
}  // namespace ksmc::scene
