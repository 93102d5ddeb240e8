#include "scene/analysis/likelihood.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "scene/analysis/pnp.hpp"
#include "scene/analysis/pose_uncertainty.hpp"
#include "scene/model/camera.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

TEST(Likelihood, GaussianInLogSpaceByHand) {
  Scene s;
  s.camera = testing::test_camera();
  s.camera.sigma_x_px = 1.0;
  s.camera.sigma_y_px = 2.0;
  s.table = testing::test_table();
  std::mt19937_64 rng(1);
  testing::add_object(s, "1", {0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0.05}), 3, 0.0, rng);
  // Move the matched image points by known offsets.
  s.objects[0].keypoints.image[0] += Eigen::Vector2d(1.0, 0.0);
  s.objects[0].keypoints.image[1] += Eigen::Vector2d(0.0, 2.0);
  s.objects[0].keypoints.image[2] += Eigen::Vector2d(-3.0, 4.0);
  const Likelihood lik(s);
  const double sum = (1.0 + 9.0) / 2.0 + (4.0 + 16.0) / (2.0 * 4.0);
  const double want = 3 * -std::log(2 * std::numbers::pi * 1.0 * 2.0) - sum;
  EXPECT_NEAR(lik.object_log_likelihood(0, s.objects[0].pose_table), want, 1e-9);
  EXPECT_NEAR(lik.log_likelihood(std::vector<Pose>{s.objects[0].pose_table}), want, 1e-9);
}

TEST(Likelihood, TwoHundredKeypointsStayFiniteAndPeakAtTruth) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(2);
  const Pose truth = testing::make_pose({0.02, 0.01, 0.08});
  testing::add_object(s, "1", {0.06, 0.04, 0.08}, truth, 200, 1.0, rng);
  const Likelihood lik(s);
  const double at_truth = lik.object_log_likelihood(0, truth);
  // About -200 (1 + log 2 pi): e^-567 as a probability, which underflows nothing in log space.
  EXPECT_TRUE(std::isfinite(at_truth));
  EXPECT_LT(at_truth, -400);
  EXPECT_GT(at_truth, -700);
  Pose moved = truth;
  moved.translation().x() += 0.003;
  EXPECT_LT(lik.object_log_likelihood(0, moved), at_truth - 50);
  EXPECT_LT(lik.rms_reprojection_px(0, truth), 1.6);
}

TEST(Likelihood, PosePriorWithoutKeypoints) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(3);
  const Pose measured = testing::make_pose({0.1, 0, 0.05});
  testing::add_object(s, "1", {0.05, 0.05, 0.05}, measured, 0, 0.0, rng);
  LikelihoodOptions opt;
  opt.pose_prior_rot_rad = 0.1;
  opt.pose_prior_trans_m = 0.01;
  const Likelihood lik(s, opt);
  EXPECT_FALSE(lik.uses_keypoints(0));
  const double at = lik.object_log_likelihood(0, measured);
  Pose shifted = measured;
  shifted.translation().z() += 0.01;  // one sigma: -1/2
  EXPECT_NEAR(lik.object_log_likelihood(0, shifted), at - 0.5, 1e-9);
  const Pose turned = testing::make_pose({0.1, 0, 0.05}, 0.2, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(lik.object_log_likelihood(0, turned), at - 2.0, 1e-9);  // two sigmas
  const double norm = -3 * std::log(0.1 * std::sqrt(2 * std::numbers::pi)) -
                      3 * std::log(0.01 * std::sqrt(2 * std::numbers::pi));
  EXPECT_NEAR(at, norm, 1e-9);
}

TEST(Likelihood, PosePriorScopeNames) {
  EXPECT_EQ(parse_pose_prior_scope("all"), PosePriorScope::All);
  EXPECT_EQ(parse_pose_prior_scope("unobserved"), PosePriorScope::Unobserved);
  EXPECT_FALSE(parse_pose_prior_scope("every"));
  EXPECT_STREQ(pose_prior_scope_name(PosePriorScope::All), "all");
  EXPECT_STREQ(pose_prior_scope_name(PosePriorScope::Unobserved), "unobserved");
  EXPECT_EQ(LikelihoodOptions{}.pose_prior_scope, PosePriorScope::Unobserved);
}

TEST(Likelihood, PosePriorOnEveryObjectAddsTheEstimateTerm) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(5);
  const Pose truth = testing::make_pose({0.02, 0.01, 0.05});
  testing::add_object(s, "1", {0.05, 0.04, 0.05}, truth, 14, 1.0, rng);
  LikelihoodOptions keypoints_only;
  LikelihoodOptions all;
  all.pose_prior_scope = PosePriorScope::All;
  all.pose_prior_rot_rad = 0.05;
  all.pose_prior_trans_m = 0.004;
  const Likelihood lk(s, keypoints_only), la(s, all);
  // At a pose 8 mm (two sigmas) along z and 0.1 rad (two sigmas) about y from the estimate.
  Pose p = testing::make_pose({0.02, 0.01, 0.058}, 0.1, Eigen::Vector3d::UnitY());
  const double norm = -3 * std::log(0.05 * std::sqrt(2 * std::numbers::pi)) -
                      3 * std::log(0.004 * std::sqrt(2 * std::numbers::pi));
  EXPECT_NEAR(la.object_log_likelihood(0, p) - lk.object_log_likelihood(0, p), norm - 2 - 2, 1e-9);
  // The whitened residuals carry the same term: six more, 1/2 |r|^2 grows by 4.
  const Eigen::VectorXd rk = lk.whitened_residuals(0, p), ra = la.whitened_residuals(0, p);
  ASSERT_EQ(ra.size(), rk.size() + 6);
  EXPECT_NEAR(0.5 * ra.squaredNorm() - 0.5 * rk.squaredNorm(), 4.0, 1e-9);
  EXPECT_NEAR(std::abs(ra(rk.size() + 1)), 2.0, 1e-9);  // the rotation about y, in sigmas
  EXPECT_NEAR(ra(rk.size() + 5), 2.0, 1e-9);            // z, in sigmas
  EXPECT_EQ(la.inlier_weights(0, p).size(), ra.size());
  // Without keypoints both scopes give the pose prior alone.
  Scene bare = s;
  bare.objects[0].keypoints = {};
  EXPECT_NEAR(Likelihood(bare, all).object_log_likelihood(0, p), norm - 4, 1e-9);
}

TEST(Likelihood, HeavyTailedPosePriorIsTheMixture) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(5);
  testing::add_object(s, "1", {0.05, 0.04, 0.05}, testing::make_pose({0.02, 0.01, 0.05}), 14, 1.0,
                      rng);
  Scene bare = s;  // the pose prior alone
  bare.objects[0].keypoints = {};
  LikelihoodOptions gauss;
  gauss.pose_prior_rot_rad = 0.05;
  gauss.pose_prior_trans_m = 0.004;
  LikelihoodOptions heavy = gauss;
  heavy.pose_prior_broad_fraction = 0.1;
  heavy.pose_prior_broad_scale = 4;
  const Likelihood lg(bare, gauss), lh(bare, heavy);
  const double norm = -3 * std::log(0.05 * std::sqrt(2 * std::numbers::pi)) -
                      3 * std::log(0.004 * std::sqrt(2 * std::numbers::pi));
  // 12 mm (3 sigma) along z: exponent -4.5 narrow, -4.5/16 broad (sigmas 4x, density / 4^6).
  const Pose p = testing::make_pose({0.02, 0.01, 0.062});
  EXPECT_NEAR(lg.object_log_likelihood(0, p), norm - 4.5, 1e-9);
  const double mix = std::log(0.9 * std::exp(-4.5) + 0.1 / std::pow(4.0, 6) * std::exp(-4.5 / 16));
  EXPECT_NEAR(lh.object_log_likelihood(0, p), norm + mix, 1e-9);
  // The IRLS weights of the six pose residuals: the narrow responsibility + the broad's / 16.
  LikelihoodOptions all = heavy;
  all.pose_prior_scope = PosePriorScope::All;
  const Likelihood la(s, all);
  const Eigen::VectorXd w = la.inlier_weights(0, p);
  const double narrow = 0.9 * std::exp(-4.5), broad = 0.1 / std::pow(4.0, 6) * std::exp(-4.5 / 16);
  const double resp = narrow / (narrow + broad);
  EXPECT_NEAR(w(w.size() - 1), resp + (1 - resp) / 16, 1e-9);
  EXPECT_EQ(w(0), 1.0);  // keypoints keep weight 1 under the Gaussian model
  heavy.pose_prior_broad_fraction = 1;
  EXPECT_NE(heavy.validate().find("pose_prior_broad_fraction"), std::string::npos);
}

TEST(Likelihood, PosePriorAlongTheLineOfSight) {
  // No keypoints: the pose term alone. Depth sigma 12 mm along the camera's ray through the
  // estimate, 4 mm across it.
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(3);
  const Pose measured = testing::make_pose({0.05, 0.02, 0.05});
  testing::add_object(s, "1", {0.05, 0.05, 0.05}, measured, 0, 0.0, rng);
  const Eigen::Vector3d eye = s.table.T_sensor_table.inverse().translation();
  const Eigen::Vector3d v = (measured.translation() - eye).normalized();
  const Eigen::Vector3d across = v.cross(Eigen::Vector3d::UnitZ()).normalized();
  LikelihoodOptions opt;
  opt.pose_prior_rot_rad = 0.1;
  opt.pose_prior_trans_m = 0.004;
  opt.pose_prior_depth_m = 0.012;
  const Likelihood lik(s, opt);
  const double root = std::sqrt(2 * std::numbers::pi);
  const double norm =
      -3 * std::log(0.1 * root) - 2 * std::log(0.004 * root) - std::log(0.012 * root);
  EXPECT_NEAR(lik.object_log_likelihood(0, measured), norm, 1e-9);
  auto moved = [&](const Eigen::Vector3d& d) {
    Pose p = measured;
    p.translation() += d;
    return lik.object_log_likelihood(0, p);
  };
  EXPECT_NEAR(moved(0.012 * v), norm - 0.5, 1e-9);       // one depth sigma
  EXPECT_NEAR(moved(0.004 * across), norm - 0.5, 1e-9);  // one sigma across
  EXPECT_NEAR(moved(0.024 * v + 0.004 * across), norm - 2.5, 1e-9);
  // Student-t along the ray (nu = 2): its curvature at the estimate is the Gaussian's, and 3
  // sigma off costs (nu + 1) / 2 log(1 + x^2 / (nu s^2)) with s^2 = sigma^2 (nu + 1) / nu.
  LikelihoodOptions t = opt;
  t.pose_prior_depth_dof = 2;
  const Likelihood lt(s, t);
  auto moved_t = [&](double along) {
    Pose p = measured;
    p.translation() += along * v;
    return lt.object_log_likelihood(0, p);
  };
  const double h = 1e-4;
  EXPECT_NEAR((moved_t(h) + moved_t(-h) - 2 * moved_t(0)) / (h * h), -1 / (0.012 * 0.012),
              1e-3 / (0.012 * 0.012));
  const double s2 = 0.012 * 0.012 * 1.5;
  const double t_norm = -3 * std::log(0.1 * root) - 2 * std::log(0.004 * root) + std::lgamma(1.5) -
                        std::lgamma(1.0) - 0.5 * std::log(2 * std::numbers::pi) -
                        0.5 * std::log(s2);
  EXPECT_NEAR(moved_t(0), t_norm, 1e-9);
  EXPECT_NEAR(moved_t(0.036), t_norm - 1.5 * std::log1p(0.036 * 0.036 / (2 * s2)), 1e-9);
  EXPECT_GT(moved_t(0.036) - moved_t(0), moved(0.036 * v) - norm);  // the tail is lighter to pay
  // The whitened residuals carry the same costs (observed object, scope all).
  Scene seen = s;
  testing::add_object(seen, "2", {0.05, 0.05, 0.05}, measured, 14, 1.0, rng);
  t.pose_prior_scope = PosePriorScope::All;
  LikelihoodOptions tk = t;
  tk.pose_prior_scope = PosePriorScope::Unobserved;
  const Likelihood la(seen, t), lk(seen, tk);
  Pose p = measured;
  p.translation() += 0.036 * v + 0.004 * across;
  const Eigen::VectorXd ra = la.whitened_residuals(1, p), rk = lk.whitened_residuals(1, p);
  EXPECT_NEAR(0.5 * (ra.squaredNorm() - rk.squaredNorm()),
              0.5 + 1.5 * std::log1p(0.036 * 0.036 / (2 * s2)), 1e-9);
  t.pose_prior_depth_dof = -1;
  EXPECT_NE(t.validate().find("pose_prior_depth_dof"), std::string::npos);
  opt.pose_prior_depth_m = -0.01;
  EXPECT_NE(opt.validate().find("pose_prior_depth_m"), std::string::npos);
}

TEST(Likelihood, PosePriorOnEveryObjectPullsTheFitTowardsTheEstimate) {
  // 14 keypoints at 1 px leave the depth uncertain by centimetres; the estimate 12 mm off along z
  // with a 4 mm sigma: the fit moves most of the way to it, and the Laplace covariance shrinks.
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(6);
  const Pose truth = testing::make_pose({0.0, 0.0, 0.04});
  testing::add_object(s, "1", {0.03, 0.03, 0.04}, truth, 14, 1.0, rng);
  s.objects[0].pose_table.translation().z() += 0.012;
  const Likelihood lk(s);
  LikelihoodOptions all;
  all.pose_prior_scope = PosePriorScope::All;
  const Likelihood la(s, all);
  const auto fk = pnp_pose(s, lk, 0, s.objects[0].pose_table);
  const auto fa = pnp_pose(s, la, 0, s.objects[0].pose_table);
  ASSERT_TRUE(fk && fa);
  const double to_estimate_k = (fk->translation() - s.objects[0].pose_table.translation()).norm();
  const double to_estimate_a = (fa->translation() - s.objects[0].pose_table.translation()).norm();
  EXPECT_LT(to_estimate_a, to_estimate_k);
  EXPECT_LT(to_estimate_a, 0.012);
  // The fit is the maximum of the combined term.
  EXPECT_GE(la.object_log_likelihood(0, *fa), la.object_log_likelihood(0, *fk));
  const auto u_k = pose_uncertainty(s, lk), u_a = pose_uncertainty(s, la);
  ASSERT_TRUE(u_k[0].from_observations && u_a[0].from_observations);
  const double worst_k = u_k[0].position_covariance.eigenvalues().real().maxCoeff();
  const double worst_a = u_a[0].position_covariance.eigenvalues().real().maxCoeff();
  EXPECT_LT(worst_a, worst_k);
  // The translation block alone is at most the prior's 4 mm per axis.
  const auto L = laplace_factor(la, 0, *fa);
  ASSERT_TRUE(L);
  const Eigen::Matrix<double, 6, 6> cov = *L * L->transpose();
  const Eigen::Matrix3d trans = cov.bottomRightCorner<3, 3>();
  EXPECT_LE(trans.eigenvalues().real().maxCoeff(), 0.004 * 0.004 * 1.001);
}

TEST(Likelihood, BehindCameraIsMinusInfinity) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(4);
  testing::add_object(s, "1", {0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0.05}), 10, 1, rng);
  const Likelihood lik(s);
  // 2 m up along the table normal puts the box behind the camera.
  EXPECT_EQ(lik.object_log_likelihood(0, testing::make_pose({0, 0, 3.0})),
            -std::numeric_limits<double>::infinity());
}

TEST(Likelihood, ValidatesOptionsAndCamera) {
  LikelihoodOptions opt;
  opt.pose_prior_trans_m = 0;
  EXPECT_EQ(opt.validate(), "pose_prior_trans_m: must be a positive number");
  Scene s;
  s.camera = testing::test_camera();
  s.camera.sigma_x_px = 0;
  EXPECT_THROW(Likelihood{s}, std::invalid_argument);
  Scene no_cam = testing::fig1_like_scene(5);
  no_cam.has_camera = false;
  EXPECT_THROW(Likelihood{no_cam}, std::invalid_argument);
}

}  // namespace
}  // namespace ksmc::scene
