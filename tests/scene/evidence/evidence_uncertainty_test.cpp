// Tests of the evidence under pose uncertainty (EvidenceOptions::uncertainty_k): tolerances that
// follow the uncertainty of a pair's gap along its separating axis, and of an object's tilt.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "scene/evidence/evidence.hpp"

namespace ksmc::scene {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
const Eigen::Vector3d kCube{0.03, 0.03, 0.03};

// One box of the table's scene with its bottom `gap` metres above the table top (negative:
// sunk into it), tilted about x by `tilt` radians.
Scene one_box(double gap, double tilt = 0) {
  Scene s;
  SceneObject o;
  o.id = o.constant = "1";
  o.half_extents = kCube;
  o.pose_table = Pose::Identity();
  o.pose_table.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  o.pose_table.translation() = Eigen::Vector3d(0.1, 0.1, kCube.z() + gap);
  s.objects.push_back(o);
  return s;
}

// Uncertainty of the box's height only: sigma_z, nothing sideways.
EvidenceOptions with_sigma_z(double sigma_z, double k) {
  EvidenceOptions o;
  o.uncertainty_k = k;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(2, 2) = sigma_z * sigma_z;
  o.position_covariance = {cov};
  return o;
}

TEST(EvidenceUncertainty, OffByDefaultTheFixedTolerances) {
  const SceneEvidence hover = compute_evidence(one_box(0.008), EvidenceOptions{});
  EXPECT_TRUE(hover.hover[1]);
  const SceneEvidence sunk = compute_evidence(one_box(-0.004), EvidenceOptions{});
  EXPECT_TRUE(sunk.at(sunk.intersect, 0, 1));
  // k > 0 without covariances is the fixed tolerances too.
  EvidenceOptions k_only;
  k_only.uncertainty_k = 2;
  EXPECT_TRUE(compute_evidence(one_box(0.008), k_only).hover[1]);
}

TEST(EvidenceUncertainty, AGapWithinKSigmaIsContact) {
  // sigma_z = 10 mm, k = 1: gaps up to 10 mm touch, 12 mm does not.
  const EvidenceOptions o = with_sigma_z(0.010, 1.0);
  const SceneEvidence near = compute_evidence(one_box(0.008), o, true);
  EXPECT_TRUE(near.at(near.contact, 0, 1)) << near.pairs[0].reason;
  EXPECT_FALSE(near.hover[1]);
  const SceneEvidence far = compute_evidence(one_box(0.012), o, true);
  EXPECT_FALSE(far.at(far.contact, 0, 1)) << far.pairs[0].reason;
  EXPECT_TRUE(far.hover[1]);
}

TEST(EvidenceUncertainty, APenetrationWithinKSigmaIsContact) {
  const EvidenceOptions o = with_sigma_z(0.010, 1.0);
  const SceneEvidence shallow = compute_evidence(one_box(-0.008), o, true);
  EXPECT_TRUE(shallow.at(shallow.contact, 0, 1)) << shallow.pairs[0].reason;
  EXPECT_FALSE(shallow.at(shallow.intersect, 0, 1));
  const SceneEvidence deep = compute_evidence(one_box(-0.014), o, true);
  EXPECT_TRUE(deep.at(deep.intersect, 0, 1)) << deep.pairs[0].reason;
}

TEST(EvidenceUncertainty, TheIntersectKCanBeSmaller) {
  EvidenceOptions o = with_sigma_z(0.010, 2.0);
  o.intersect_uncertainty_k = 0.5;  // intersect beyond max(2 mm, 5 mm)
  const SceneEvidence ev = compute_evidence(one_box(-0.008), o, true);
  EXPECT_TRUE(ev.at(ev.intersect, 0, 1)) << ev.pairs[0].reason;
  const SceneEvidence gap = compute_evidence(one_box(0.015), o);
  EXPECT_TRUE(gap.at(gap.contact, 0, 1));  // 15 mm <= 2 x 10 mm
}

TEST(EvidenceUncertainty, OnlyTheGapsDirectionCounts) {
  // A large sideways uncertainty does not widen the vertical gap's tolerance.
  EvidenceOptions o;
  o.uncertainty_k = 1;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = cov(1, 1) = 0.03 * 0.03;
  o.position_covariance = {cov};
  EXPECT_TRUE(compute_evidence(one_box(0.008), o).hover[1]);
}

TEST(EvidenceUncertainty, TiltWithinKSigmaIsStable) {
  EvidenceOptions o = with_sigma_z(0.001, 1.0);
  o.tilt_sigma_rad = {8 * kDegree};
  EXPECT_TRUE(compute_evidence(one_box(0.0, 7 * kDegree), o).stable[1]);
  EXPECT_FALSE(compute_evidence(one_box(0.0, 9 * kDegree), o).stable[1]);
  EXPECT_FALSE(compute_evidence(one_box(0.0, 7 * kDegree), EvidenceOptions{}).stable[1]);
}

TEST(EvidenceUncertainty, TheTiltTestWithTwoDegreesOfFreedom) {
  // The K of a 2-D magnitude at the 1-D interval's coverage: exp(-r^2/2) = erfc(K/sqrt 2).
  EXPECT_DOUBLE_EQ(tilt_test_k(2.5, 1), 2.5);
  EXPECT_NEAR(tilt_test_k(2.5, 2), 2.9626, 1e-4);
  EXPECT_NEAR(tilt_test_k(1.0, 2), std::sqrt(-2 * std::log(0.317310507862914)), 1e-12);
  EXPECT_DOUBLE_EQ(tilt_test_k(0.0, 2), 0.0);
  // sigma_tilt = 2 deg, K = 2.5: a 5.5 deg tilt is past 5 deg (dof 1), within 5.93 deg (dof 2: 2.96
  // sigmas).
  EvidenceOptions o = with_sigma_z(0.001, 2.5);
  o.tilt_sigma_rad = {2 * kDegree};
  EXPECT_FALSE(compute_evidence(one_box(0.0, 5.5 * kDegree), o).stable[1]);
  o.tilt_dof = 2;
  EXPECT_TRUE(compute_evidence(one_box(0.0, 5.5 * kDegree), o).stable[1]);
  EXPECT_FALSE(compute_evidence(one_box(0.0, 6.1 * kDegree), o).stable[1]);
  // Without uncertainty the paper's 5 deg, whatever the dof.
  EvidenceOptions fixed;
  fixed.tilt_dof = 2;
  EXPECT_FALSE(compute_evidence(one_box(0.0, 5.5 * kDegree), fixed).stable[1]);
}

TEST(EvidenceUncertainty, ValidateNamesTheField) {
  EvidenceOptions o;
  o.uncertainty_k = -1;
  EXPECT_NE(o.validate().find("uncertainty_k"), std::string::npos);
  EvidenceOptions d;
  d.tilt_dof = 3;
  EXPECT_NE(d.validate().find("tilt_dof"), std::string::npos);
}

}  // namespace
}  // namespace ksmc::scene
