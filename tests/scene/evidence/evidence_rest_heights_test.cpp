// Tests of EvidenceOptions::rest_heights: a stable object rests on the highest of its supports,
// and a second support whose rest top lies more than the contact distance lower is not in contact.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>
#include <tuple>
#include <vector>

#include "scene/evidence/evidence.hpp"

namespace ksmc::scene {
namespace {

Scene with_boxes(
    const std::vector<std::tuple<std::string, Eigen::Vector3d, Eigen::Vector3d>>& boxes) {
  Scene s;
  for (const auto& [id, centre, half] : boxes) {
    SceneObject o;
    o.id = o.constant = id;
    o.half_extents = half;
    o.pose_table = Pose::Identity();
    o.pose_table.translation() = centre;
    s.objects.push_back(o);
  }
  return s;
}

// Box "A" 60 mm tall and box "B" (`b_height` tall, its bottom `b_lift` above the table) side by
// side on the table; box "C" resting on A's top and reaching 30 mm over B.
Scene overhang(double b_height, double b_lift) {
  const Eigen::Vector3d a_half{0.04, 0.04, 0.03}, c_half{0.05, 0.04, 0.02};
  const Eigen::Vector3d b_half{0.04, 0.04, b_height / 2};
  return with_boxes({{"A", {0.0, 0.0, 0.03}, a_half},
                     {"B", {0.081, 0.0, b_lift + b_height / 2}, b_half},
                     {"C", {0.06, 0.0, 0.06 + 0.02}, c_half}});
}

// The paper's tolerances with a wider contact distance (8 mm) standing in for the K sigma
// tolerance of a measured pose, and the command line's footprint rule for higher (a box beside a
// lower one is not above it).
EvidenceOptions options(bool rest_heights) {
  EvidenceOptions o;
  o.contact_distance_m = 0.008;
  o.higher_overlap_m = 0.01;
  o.rest_heights = rest_heights;
  return o;
}

TEST(EvidenceRestHeights, AnOverhangIsNotAContact) {
  // B is 50 mm tall but measured 6 mm high: its top 4 mm under C's bottom, within 8 mm.
  const Scene s = overhang(0.050, 0.006);
  const SceneEvidence off = compute_evidence(s, options(false), true);
  EXPECT_TRUE(off.at(off.contact, 2, 3));  // bodies: 0 table, 1 A, 2 B, 3 C
  EXPECT_TRUE(off.at(off.higher, 3, 2));
  const SceneEvidence on = compute_evidence(s, options(true), true);
  // C rests on A (top at 60 mm); B's top rests at 50 mm: 10 mm lower, more than 8 mm.
  EXPECT_FALSE(on.at(on.contact, 2, 3));
  EXPECT_FALSE(on.at(on.contact, 3, 2));
  EXPECT_TRUE(on.at(on.contact, 1, 3));
  EXPECT_TRUE(on.at(on.contact, 0, 2));  // B still stands on the table
  EXPECT_FALSE(on.hover[2]);
  EXPECT_FALSE(on.hover[3]);
  const PairEvidence& pe = on.pairs.back();  // the last pair is (2, 3)
  ASSERT_EQ(pe.a, 2u);
  ASSERT_EQ(pe.b, 3u);
  EXPECT_FALSE(pe.contact);
  EXPECT_EQ(pe.kind, ContactKind::None);
  EXPECT_NE(pe.reason.find("rest heights"), std::string::npos) << pe.reason;
  EXPECT_NE(pe.reason.find("C rests on A"), std::string::npos) << pe.reason;
  EXPECT_NE(pe.reason.find("10.00 mm"), std::string::npos) << pe.reason;
  // Everything else is as without rest heights.
  EXPECT_EQ(on.stable, off.stable);
  EXPECT_EQ(on.higher, off.higher);
  EXPECT_EQ(on.intersect, off.intersect);
}

TEST(EvidenceRestHeights, TopsWithinTheContactDistanceBothSupport) {
  // B 55 mm tall: its rest top 5 mm below A's, within 8 mm: a second support, as measured.
  const Scene s = overhang(0.055, 0.003);
  const SceneEvidence on = compute_evidence(s, options(true), true);
  EXPECT_TRUE(on.at(on.contact, 2, 3)) << on.pairs.back().reason;
  EXPECT_TRUE(on.at(on.contact, 1, 3));
}

TEST(EvidenceRestHeights, ASupportOfUnknownHeightIsKept) {
  // B hovers 20 mm above the table (it rests on nothing): its rest height is unknown, so its
  // measured contact with C stays.
  const Scene s = overhang(0.036, 0.020);
  const SceneEvidence on = compute_evidence(s, options(true), true);
  EXPECT_FALSE(on.hover[2]);  // B touches A and C
  EXPECT_FALSE(on.at(on.contact, 0, 2));
  EXPECT_TRUE(on.at(on.contact, 2, 3)) << on.pairs.back().reason;
}

TEST(EvidenceRestHeights, HeightsFollowTheSupportTree) {
  // A stack D (40 mm) on E (40 mm) on the table: D's rest top is 80 mm. F (70 mm) beside it, and
  // G resting on D reaching over F (measured 3 mm above F's top): F's top is 10 mm lower.
  const Scene s = with_boxes({{"E", {0.0, 0.0, 0.02}, {0.04, 0.04, 0.02}},
                              {"D", {0.0, 0.0, 0.06}, {0.04, 0.04, 0.02}},
                              {"F", {0.081, 0.0, 0.035 + 0.007}, {0.04, 0.04, 0.035}},
                              {"G", {0.06, 0.0, 0.08 + 0.02}, {0.05, 0.04, 0.02}}});
  const SceneEvidence off = compute_evidence(s, options(false), true);
  EXPECT_TRUE(off.at(off.contact, 3, 4));
  const SceneEvidence on = compute_evidence(s, options(true), true);
  EXPECT_FALSE(on.at(on.contact, 3, 4)) << on.pairs.back().reason;
  EXPECT_TRUE(on.at(on.contact, 2, 4));
  EXPECT_TRUE(on.at(on.contact, 1, 2));
}

TEST(EvidenceRestHeights, TheRestExtentIsTheSizeAlongTheNearlyVerticalAxis) {
  Box b;
  b.half_extents = {0.05, 0.02, 0.01};
  EXPECT_DOUBLE_EQ(rest_extent(b), 0.02);
  // On its side (box x along table z), tilted 3 degrees: still its x size.
  b.axes = (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitY()))
               .toRotationMatrix();
  EXPECT_DOUBLE_EQ(rest_extent(b), 0.10);
}

}  // namespace
}  // namespace ksmc::scene
