// Tests of the tolerances for a whole scene (EvidenceOptions::intersect_scope, contact_scope,
// tilt_scope): Sidak's correction of the K sigma tests for the number of objects, applied to the
// resting pairs (two stable bodies) only.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "scene/evidence/evidence.hpp"

namespace ksmc::scene {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const Eigen::Vector3d kScopeCube{0.03, 0.03, 0.03};

double std_normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// Box 1 with its bottom `gap` metres above the table top (negative: sunk), tilted about x by
// `tilt`, and `others` more cubes resting on the table far from it and from each other.
Scene row_of_boxes(double gap, double tilt, std::size_t others) {
  Scene s;
  for (std::size_t i = 0; i <= others; ++i) {
    SceneObject o;
    o.id = o.constant = std::to_string(i + 1);
    o.half_extents = kScopeCube;
    o.pose_table = Pose::Identity();
    if (i == 0)
      o.pose_table.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
    o.pose_table.translation() = Eigen::Vector3d(0.1 + 0.2 * static_cast<double>(i), 0.1,
                                                 kScopeCube.z() + (i == 0 ? gap : 0));
    s.objects.push_back(o);
  }
  return s;
}

// sigma_z for every object, nothing sideways; the tilt sigma 1 degree.
EvidenceOptions scope_sigma_z(const Scene& s, double sigma_z, double k) {
  EvidenceOptions o;
  o.uncertainty_k = k;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(2, 2) = sigma_z * sigma_z;
  o.position_covariance.assign(s.objects.size(), cov);
  o.tilt_sigma_rad.assign(s.objects.size(), 1 * kDeg);
  return o;
}

TEST(EvidenceScope, SidakKeepsTheRateOfTheWholeScene) {
  EXPECT_DOUBLE_EQ(sidak_k(2.5, 1), 2.5);
  EXPECT_DOUBLE_EQ(sidak_k(2.5, 0), 2.5);
  EXPECT_DOUBLE_EQ(sidak_k(0.0, 30), 0.0);
  EXPECT_DOUBLE_EQ(sidak_k(50.0, 30), 50.0);  // past double's tail: unchanged, no throw
  for (std::size_t m : {2, 5, 15, 30, 1000}) {
    const double k = sidak_k(2.5, m);
    // All m tests pass together as often as one passes at 2.5.
    EXPECT_NEAR(std::pow(std_normal_cdf(k), static_cast<double>(m)), std_normal_cdf(2.5), 1e-12)
        << m;
    EXPECT_GT(k, sidak_k(2.5, m - 1)) << m;
  }
  EXPECT_NEAR(sidak_k(2.5, 5), 3.0245, 1e-4);
  EXPECT_NEAR(sidak_k(2.5, 30), 3.5302, 1e-4);
}

TEST(EvidenceScope, TheSceneScopeRaisesTheKWithTheObjects) {
  const Scene s = row_of_boxes(0, 0, 14);
  EvidenceOptions o = scope_sigma_z(s, 0.003, 2.5);
  EXPECT_DOUBLE_EQ(scene_intersect_k(o, 15), 2.5);
  EXPECT_DOUBLE_EQ(scene_contact_k(o, 15), 2.5);
  EXPECT_DOUBLE_EQ(scene_tilt_k(o, 15), 2.5);
  o.intersect_scope = o.contact_scope = o.tilt_scope = TestScope::Scene;
  EXPECT_NEAR(scene_intersect_k(o, 15), 3.3425, 1e-4);
  EXPECT_NEAR(scene_contact_k(o, 15), 3.3425, 1e-4);
  EXPECT_NEAR(scene_tilt_k(o, 15), 3.3425, 1e-4);
  o.intersect_uncertainty_k = 2.0;  // the intersect K of its own goes through the correction
  EXPECT_DOUBLE_EQ(scene_intersect_k(o, 1), 2.0);
  EXPECT_NEAR(scene_intersect_k(o, 15), sidak_k(2.0, 15), 1e-12);
  o.tilt_dof = 2;
  EXPECT_NEAR(scene_tilt_k(o, 15), tilt_test_k(sidak_k(2.5, 15), 2), 1e-12);
}

TEST(EvidenceScope, ASunkRestingBoxOfABigSceneIsInContact) {
  // sigma_z 3 mm: one test at K = 2.5 reads 9 mm into the table as intersecting (> 7.5 mm);
  // 15 objects at K = 3.34 (10.0 mm) take it for a resting box with a depth error.
  const Scene s = row_of_boxes(-0.009, 0, 14);
  EvidenceOptions o = scope_sigma_z(s, 0.003, 2.5);
  const SceneEvidence single = compute_evidence(s, o, true);
  EXPECT_TRUE(single.at(single.intersect, 0, 1)) << single.pairs[0].reason;
  o.intersect_scope = TestScope::Scene;
  const SceneEvidence scene = compute_evidence(s, o, true);
  EXPECT_TRUE(scene.at(scene.contact, 0, 1)) << scene.pairs[0].reason;
  EXPECT_FALSE(scene.at(scene.intersect, 0, 1));
  // One object alone: the scene's K is the single test's.
  const Scene alone = row_of_boxes(-0.009, 0, 0);
  EvidenceOptions a = scope_sigma_z(alone, 0.003, 2.5);
  a.intersect_scope = TestScope::Scene;
  const SceneEvidence one = compute_evidence(alone, a);
  EXPECT_TRUE(one.at(one.intersect, 0, 1));
}

TEST(EvidenceScope, ATiltedBoxKeepsTheSingleTestsK) {
  // The same penetration by a box tilted 20 degrees (no resting contact): intersecting under
  // either scope.
  const Scene s = row_of_boxes(-0.009, 20 * kDeg, 14);
  EvidenceOptions o = scope_sigma_z(s, 0.003, 2.5);
  o.intersect_scope = o.contact_scope = o.tilt_scope = TestScope::Scene;
  const SceneEvidence ev = compute_evidence(s, o, true);
  EXPECT_FALSE(ev.stable[1]);
  EXPECT_TRUE(ev.at(ev.intersect, 0, 1)) << ev.pairs[0].reason;
}

TEST(EvidenceScope, ALiftedRestingBoxOfABigSceneIsInContact) {
  // 9 mm above the table top: hovering at K = 2.5 (7.5 mm), in contact at 3.34 (10.0 mm).
  const Scene s = row_of_boxes(0.009, 0, 14);
  EvidenceOptions o = scope_sigma_z(s, 0.003, 2.5);
  EXPECT_TRUE(compute_evidence(s, o).hover[1]);
  o.contact_scope = TestScope::Scene;
  const SceneEvidence ev = compute_evidence(s, o, true);
  EXPECT_FALSE(ev.hover[1]);
  EXPECT_TRUE(ev.at(ev.contact, 0, 1)) << ev.pairs[0].reason;
}

TEST(EvidenceScope, TheTiltBoundGrowsWithTheScene) {
  // sigma_tilt 2 degrees: 5.5 degrees is past max(5, 2.5 x 2) = 5 degrees, within 3.34 x 2.
  Scene s = row_of_boxes(0, 5.5 * kDeg, 14);
  EvidenceOptions o = scope_sigma_z(s, 0.003, 2.5);
  o.tilt_sigma_rad.assign(s.objects.size(), 2 * kDeg);
  EXPECT_FALSE(compute_evidence(s, o).stable[1]);
  o.tilt_scope = TestScope::Scene;
  EXPECT_TRUE(compute_evidence(s, o).stable[1]);
  // 7 degrees is past 6.68.
  s = row_of_boxes(0, 7 * kDeg, 14);
  EXPECT_FALSE(compute_evidence(s, o).stable[1]);
}

TEST(EvidenceScope, ScopeNames) {
  EXPECT_EQ(parse_test_scope("pair"), TestScope::Single);
  EXPECT_EQ(parse_test_scope("object"), TestScope::Single);
  EXPECT_EQ(parse_test_scope("scene"), TestScope::Scene);
  EXPECT_FALSE(parse_test_scope("scenes").has_value());
  EXPECT_STREQ(test_scope_name(TestScope::Scene), "scene");
}

}  // namespace
}  // namespace ksmc::scene
