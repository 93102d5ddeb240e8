#include "scene/analysis/likelihood.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
