// Tests of scene/evidence/evidence.cpp on hand-built scenes: every predicate, every contact kind,
// flush stacks, tolerances just inside and just outside, containment, the table.
#include "scene/evidence/evidence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "tests/scene/test_boxes.hpp"

namespace ksmc::scene {
namespace {

using testing::box;
using testing::rot;
const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();
constexpr double kPi = std::numbers::pi;

// A scene whose objects are given in the table frame.
struct Builder {
  Scene scene;
  Builder& add(const std::string& id, Eigen::Vector3d centre, Eigen::Vector3d half,
               Eigen::Matrix3d R = Eigen::Matrix3d::Identity()) {
    SceneObject o;
    o.id = o.constant = id;
    o.half_extents = half;
    o.pose_table = Pose::Identity();
    o.pose_table.linear() = R;
    o.pose_table.translation() = centre;
    scene.objects.push_back(o);
    return *this;
  }
  SceneEvidence evidence(const EvidenceOptions& opt = {}) const {
    return compute_evidence(scene, opt, true);
  }
};

const Eigen::Vector3d kCube{0.05, 0.05, 0.05};

TEST(Evidence, BoxOnTheTable) {
  Builder b;
  b.add("1", {0.1, 0.1, 0.05}, kCube);
  const SceneEvidence ev = b.evidence();
  ASSERT_EQ(ev.num_bodies, 2u);
  EXPECT_TRUE(ev.at(ev.contact, 0, 1));
  EXPECT_TRUE(ev.at(ev.contact, 1, 0));
  EXPECT_FALSE(ev.at(ev.intersect, 0, 1));
  EXPECT_EQ(ev.pairs[0].kind, ContactKind::Face);
  EXPECT_TRUE(ev.stable[0]);
  EXPECT_TRUE(ev.stable[1]);
  EXPECT_FALSE(ev.hover[0]);
  EXPECT_FALSE(ev.hover[1]);
  EXPECT_TRUE(ev.at(ev.higher, 1, 0));
  EXPECT_FALSE(ev.at(ev.higher, 0, 1));
}

TEST(Evidence, TheTableIsStableAndNeverHovers) {
  Builder b;
  b.add("1", {0.1, 0.1, 0.5}, kCube);  // far above
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.stable[0]);
  EXPECT_FALSE(ev.hover[0]);
  EXPECT_TRUE(ev.hover[1]);
}

TEST(Evidence, FlushStackIsContactNeverIntersect) {
  // Exactly touching faces, also with the upper box turned about z and with odd sizes whose
  // sums are not exact in binary.
  for (double turn : {0.0, 0.3, kPi / 4}) {
    Builder b;
    b.add("A", {0.1, 0.2, 0.037}, {0.07, 0.05, 0.037});
    b.add("B", {0.1, 0.2, 0.074 + 0.0213}, {0.03, 0.03, 0.0213}, rot(kZ, turn));
    const SceneEvidence ev = b.evidence();
    EXPECT_TRUE(ev.at(ev.contact, 1, 2)) << turn;
    EXPECT_FALSE(ev.at(ev.intersect, 1, 2)) << turn;
    EXPECT_EQ(ev.pairs[2].kind, ContactKind::Face) << ev.pairs[2].reason;
    EXPECT_TRUE(ev.at(ev.higher, 2, 1));
    EXPECT_FALSE(ev.at(ev.contact, 0, 2));  // the upper box does not touch the table
    EXPECT_FALSE(ev.hover[2]);
  }
}

TEST(Evidence, VertexContact) {
  // A cube standing on one corner: rotate so that the body diagonal is vertical.
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(1, 1, 1).normalized(), kZ)
          .toRotationMatrix();
  Builder b;
  b.add("1", {0, 0, 0.05 * std::sqrt(3.0)}, kCube, R);
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.at(ev.contact, 0, 1)) << ev.pairs[0].reason;
  EXPECT_EQ(ev.pairs[0].kind, ContactKind::Vertex) << ev.pairs[0].reason;
  EXPECT_FALSE(ev.stable[1]);
}

TEST(Evidence, EdgeContact) {
  // A cube resting on one edge (turned 45 degrees about x).
  Builder b;
  b.add("1", {0, 0, 0.05 * std::sqrt(2.0)}, kCube, rot(kX, kPi / 4));
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.at(ev.contact, 0, 1));
  EXPECT_EQ(ev.pairs[0].kind, ContactKind::Edge) << ev.pairs[0].reason;
  EXPECT_FALSE(ev.stable[1]);  // x is horizontal, y and z are 45 degrees from vertical
}

TEST(Evidence, EdgeContactBetweenCrossedBars) {
  // Two bars whose edges cross: no vertex of either touches the other.
  Builder b;
  const double s = std::sqrt(0.5);
  b.add("A", {0, 0, 0.3}, {0.2, 0.02, 0.02}, rot(kX, kPi / 4));
  b.add("B", {0, 0, 0.3 + 2 * 0.02 / s}, {0.02, 0.2, 0.02}, rot(kY, kPi / 4));
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.at(ev.contact, 1, 2)) << ev.pairs[2].reason;
  EXPECT_EQ(ev.pairs[2].kind, ContactKind::Edge);
}

TEST(Evidence, GapJustInsideAndJustOutsideTheContactDistance) {
  for (double gap : {0.0049, 0.0051}) {
    Builder b;
    b.add("1", {0, 0, 0.05 + gap}, kCube);
    const SceneEvidence ev = b.evidence();
    EXPECT_EQ(ev.at(ev.contact, 0, 1), gap < 0.005) << gap << " " << ev.pairs[0].reason;
    EXPECT_EQ(ev.hover[1] != 0, gap > 0.005);
    EXPECT_NEAR(ev.pairs[0].distance, gap, 1e-6);
  }
}

TEST(Evidence, DiagonalGapUsesTheEuclideanDistance) {
  // Corner to corner, 4 mm per axis: the SAT gap (4 mm) is inside the tolerance but the
  // distance (6.9 mm) is not.
  Builder b;
  b.add("A", {0, 0, 0.05}, kCube);
  b.add("B", {0.104, 0.104, 0.154}, kCube);
  const SceneEvidence ev = b.evidence();
  EXPECT_FALSE(ev.at(ev.contact, 1, 2)) << ev.pairs[2].reason;
  EXPECT_NEAR(ev.pairs[2].distance, 0.004 * std::sqrt(3.0), 1e-5);
  EXPECT_TRUE(ev.hover[2]);
}

TEST(Evidence, DepthJustInsideAndJustOutsideTheIntersectDepth) {
  for (double depth : {0.0019, 0.0021}) {
    Builder b;
    b.add("1", {0, 0, 0.05 - depth}, kCube);
    const SceneEvidence ev = b.evidence();
    EXPECT_EQ(ev.at(ev.contact, 0, 1), depth < 0.002) << ev.pairs[0].reason;
    EXPECT_EQ(ev.at(ev.intersect, 0, 1), depth > 0.002) << ev.pairs[0].reason;
    EXPECT_NEAR(ev.pairs[0].distance, -depth, 1e-12);
  }
}

TEST(Evidence, ContainmentIsIntersectEvenWhenShallow) {
  // A thin plate inside a box, 0.5 mm from its wall: pushing it out takes 1.5 mm (less than the
  // intersect depth), but one box contains the other.
  Builder b;
  b.add("Big", {0, 0, 0.1}, {0.1, 0.1, 0.1});
  b.add("Plate", {0, 0, 0.2 - 0.0005 - 0.0005}, {0.05, 0.05, 0.0005});
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.at(ev.intersect, 1, 2)) << ev.pairs[2].reason;
  EXPECT_TRUE(ev.pairs[2].contained);
  EXPECT_FALSE(ev.at(ev.contact, 1, 2));
}

TEST(Evidence, StableWithinTheVerticalAngle) {
  const double limit = EvidenceOptions{}.vertical_angle_rad;
  for (double tilt : {limit - 0.002, limit + 0.002}) {
    Builder b;
    b.add("1", {0, 0, 0.3}, kCube, rot(Eigen::Vector3d(1, 0.3, 0), tilt));
    EXPECT_EQ(b.evidence().stable[1] != 0, tilt < limit) << tilt;
  }
  Builder lying;  // lying on its side is stable too: an edge is vertical
  lying.add("1", {0, 0, 0.05}, {0.1, 0.05, 0.02}, rot(kX, kPi / 2));
  EXPECT_TRUE(lying.evidence().stable[1]);
}

TEST(Evidence, HigherSideBySideLeaningAndHovering) {
  // The paper's Fig. 1 pattern: 2 and 3 side by side (3 shorter), 4 leaning on 3, 5 above 2.
  Builder b;
  b.add("2", {0, 0.10, 0.05}, {0.04, 0.04, 0.05});
  b.add("3", {0, 0.18, 0.04}, {0.04, 0.04, 0.04});
  b.add("5", {0, 0.10, 0.16}, {0.035, 0.035, 0.03});
  // 4: a board 30 x 6 x 2 cm at 60 degrees, its lower edge on the table, its underside on the
  // top edge of 3 (x = 0.04, z = 0.08).
  const double cz = 0.15 * std::sin(kPi / 3) + 0.01 * std::cos(kPi / 3);
  const double cx = 0.04 + ((0.08 - cz) * std::cos(kPi / 3) + 0.01) / std::sin(kPi / 3);
  b.add("4", {cx, 0.18, cz}, {0.15, 0.03, 0.01}, rot(kY, kPi / 3));
  const SceneEvidence ev = b.evidence();
  EXPECT_FALSE(ev.at(ev.higher, 1, 2));  // side by side: no support either way
  EXPECT_FALSE(ev.at(ev.higher, 2, 1));
  EXPECT_TRUE(ev.at(ev.higher, 3, 1));  // (5, 2)
  EXPECT_TRUE(ev.at(ev.higher, 4, 1));  // (4, 2)
  EXPECT_TRUE(ev.at(ev.higher, 4, 2));  // (4, 3)
  EXPECT_TRUE(ev.at(ev.contact, 1, 2));
  EXPECT_TRUE(ev.hover[3]);
  EXPECT_FALSE(ev.stable[4]);
  EXPECT_TRUE(ev.at(ev.contact, 4, 2));  // leaning on 3 ...
  EXPECT_TRUE(ev.at(ev.contact, 4, 0));  // ... and standing on the table
  EXPECT_FALSE(ev.at(ev.contact, 4, 1));
  EXPECT_FALSE(ev.at(ev.intersect, 4, 2));
  // The literal reading (centres) makes the taller 2 "higher" than 3 next to it.
  EvidenceOptions centre;
  centre.higher_rule = HigherRule::Centre;
  EXPECT_TRUE(b.evidence(centre).at(b.evidence(centre).higher, 1, 2));
}

TEST(Evidence, BoxSunkIntoTheTableIntersectsIt) {
  Builder b;
  b.add("1", {0, 0, 0.02}, kCube);
  const SceneEvidence ev = b.evidence();
  EXPECT_TRUE(ev.at(ev.intersect, 0, 1));
  EXPECT_FALSE(ev.at(ev.contact, 0, 1));
  EXPECT_FALSE(ev.hover[1]);
}

TEST(Evidence, TolerancesAreOptions) {
  Builder b;
  b.add("1", {0, 0, 0.05 + 0.008}, kCube);
  EvidenceOptions wide;
  wide.contact_distance_m = 0.01;
  EXPECT_FALSE(b.evidence().at(b.evidence().contact, 0, 1));
  EXPECT_TRUE(b.evidence(wide).at(b.evidence(wide).contact, 0, 1));
}

TEST(EvidenceOptions, ValidateNamesTheField) {
  EXPECT_EQ(EvidenceOptions{}.validate(), "");
  EvidenceOptions o;
  o.contact_distance_m = -1;
  EXPECT_NE(o.validate().find("contact_distance_m"), std::string::npos);
  o = {};
  o.intersect_depth_m = std::nan("");
  EXPECT_NE(o.validate().find("intersect_depth_m"), std::string::npos);
  o = {};
  o.vertical_angle_rad = 1.0;
  EXPECT_NE(o.validate().find("vertical_angle_rad"), std::string::npos);
  o = {};
  o.higher_margin_m = -0.01;
  EXPECT_NE(o.validate().find("higher_margin_m"), std::string::npos);
}

TEST(Evidence, PosesMustMatchTheObjects) {
  Builder b;
  b.add("1", {0, 0, 0.05}, kCube);
  std::vector<Pose> none;
  EXPECT_THROW(compute_evidence(b.scene, none, {}), std::invalid_argument);
}

TEST(Evidence, FootprintOverlap) {
  // Upright 10 cm cubes: side by side with a 1 cm gap, stacked with a 3 cm offset, turned 45 deg.
  const Box base = box({0, 0, 0.05}, {0.05, 0.05, 0.05});
  EXPECT_NEAR(footprint_overlap(base, box({0.11, 0, 0.05}, {0.05, 0.05, 0.05})), -0.01, 1e-12);
  EXPECT_NEAR(footprint_overlap(base, box({0.03, 0, 0.15}, {0.05, 0.05, 0.05})), 0.07, 1e-12);
  const Box turned = box({0.12, 0, 0.15}, {0.05, 0.05, 0.05}, rot(kZ, kPi / 4));
  // Along x the turned cube spans 0.12 +- 0.0707: 0.0493 .. 0.1907, the base -0.05 .. 0.05.
  EXPECT_NEAR(footprint_overlap(base, turned), 0.05 - (0.12 - 0.05 * std::sqrt(2.0)), 1e-9);
  EXPECT_DOUBLE_EQ(footprint_overlap(base, turned), footprint_overlap(turned, base));
}

TEST(Evidence, HigherNeedsFootprintOverlapWhenAsked) {
  // A 10 cm cube on a 10 cm cube (upper), next to a 6 cm one on the table (touching its side):
  // the upper cube's centre (15 cm) is above the low box's top (6 cm), but not over it.
  Builder b;
  b.add("1", {0, 0, 0.05}, {0.05, 0.05, 0.05})
      .add("2", {0, 0, 0.15}, {0.05, 0.05, 0.05})
      .add("3", {0.081, 0, 0.03}, {0.03, 0.03, 0.03});
  EvidenceOptions paper;
  EXPECT_TRUE(b.evidence(paper).at(b.evidence(paper).higher, 2, 3));  // the paper's higher
  EvidenceOptions o;
  o.higher_overlap_m = 0.01;
  const SceneEvidence ev = b.evidence(o);
  EXPECT_FALSE(ev.at(ev.higher, 2, 3));  // 2 is not over 3
  EXPECT_TRUE(ev.at(ev.higher, 2, 1));   // 2 rests on 1
  EXPECT_TRUE(ev.at(ev.higher, 1, 0));   // everything is over the table
  EXPECT_TRUE(ev.at(ev.higher, 3, 0));
  o.higher_overlap_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(o.validate().find("higher_overlap_m"), std::string::npos);
}

}  // namespace
}  // namespace ksmc::scene
