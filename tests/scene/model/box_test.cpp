// Tests of scene/model/box.cpp (closed-form SAT, point-box distance, containment) and the
// cross-check against FCL (scene/evidence/fcl_box.cpp).
#include "scene/model/box.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "scene/evidence/fcl_box.hpp"
#include "tests/scene/test_boxes.hpp"

namespace ksmc::scene {
namespace {

using testing::box;
using testing::rot;
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

TEST(SatBoxBox, FaceGapIsExact) {
  const Box a = box({0, 0, 0}, {0.1, 0.1, 0.1});
  const Box b = box({0.25, 0, 0}, {0.05, 0.05, 0.05});
  const SatResult r = sat_box_box(a, b);
  EXPECT_NEAR(r.separation, 0.1, 1e-12);
  EXPECT_NEAR(r.axis.x(), 1.0, 1e-12);
  EXPECT_NEAR(fcl_box_distance(a, b), 0.1, 1e-6);
}

TEST(SatBoxBox, DiagonalGapIsOnlyALowerBound) {
  // Corner to corner: the distance is sqrt(3) * 0.01, the best axis gap only 0.01.
  const Box a = box({0, 0, 0}, {0.1, 0.1, 0.1});
  const Box b = box({0.21, 0.21, 0.21}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(sat_box_box(a, b).separation, 0.01, 1e-12);
  EXPECT_NEAR(fcl_box_distance(a, b), std::sqrt(3.0) * 0.01, 1e-6);
}

TEST(SatBoxBox, PenetrationDepthIsTheSmallestOverlap) {
  const Box a = box({0, 0, 0}, {0.1, 0.1, 0.1});
  const Box b = box({0.17, 0.05, 0}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(sat_box_box(a, b).separation, -0.03, 1e-12);
}

TEST(SatBoxBox, EdgeEdgeAxisSeparatesCrossedBars) {
  // Two bars rotated 45 degrees about different axes so that only a cross-product axis
  // separates them: edge to edge, 1 cm apart along z.
  const double s = std::sqrt(0.5);
  const Box a =
      box({0, 0, 0}, {0.2, 0.02, 0.02}, rot(Eigen::Vector3d::UnitX(), std::numbers::pi / 4));
  const Box b = box({0, 0, 2 * 0.02 / s + 0.01}, {0.02, 0.2, 0.02},
                    rot(Eigen::Vector3d::UnitY(), std::numbers::pi / 4));
  const SatResult r = sat_box_box(a, b);
  EXPECT_NEAR(r.separation, 0.01, 1e-9);
  EXPECT_GE(r.axis_index, 6);
  EXPECT_NEAR(fcl_box_distance(a, b), 0.01, 1e-6);
}

TEST(PointBoxDistance, InsideOnAndOutside) {
  const Box b = box({0, 0, 0}, {0.1, 0.2, 0.3}, rot(kZ, 0.3));
  EXPECT_EQ(point_box_distance(b, {0, 0, 0}), 0.0);
  EXPECT_NEAR(point_box_distance(b, {0, 0, 0.35}), 0.05, 1e-12);
  const Box c = box({0, 0, 0}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(point_box_distance(c, {0.2, 0.2, 0.1}), std::sqrt(0.02), 1e-12);
}

TEST(BoxContains, InnerOuterAndTouching) {
  const Box outer = box({0, 0, 0}, {0.1, 0.1, 0.1});
  EXPECT_TRUE(box_contains(outer, box({0.02, 0, 0}, {0.05, 0.05, 0.05}, rot(kZ, 0.2))));
  EXPECT_FALSE(box_contains(outer, box({0.08, 0, 0}, {0.05, 0.05, 0.05})));
  EXPECT_FALSE(box_contains(box({0, 0, 0}, {0.05, 0.05, 0.05}), outer));
  EXPECT_TRUE(box_contains(outer, outer));
}

TEST(BoxHeights, MinAndMaxZOfATiltedBox) {
  const Box b =
      box({0, 0, 1}, {0.1, 0.1, 0.1}, rot(Eigen::Vector3d::UnitX(), std::numbers::pi / 4));
  EXPECT_NEAR(b.max_z() - 1, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(b.min_z() - 1, -0.1 * std::sqrt(2.0), 1e-12);
}

// SAT against FCL on random pairs: overlap verdicts agree away from touching; the SAT gap is a
// lower bound of FCL's distance; FCL's reported depth is within [0.95, 1.06] of the SAT depth
// (FCL's box-box depth may exceed the minimum by up to ~5 %).
TEST(SatVersusFcl, RandomPairsAgree) {
  std::mt19937_64 rng(20240601);
  int separated = 0, overlapping = 0;
  for (int i = 0; i < 3000; ++i) {
    const Box a = testing::random_box(rng);
    const Box b = testing::random_box(rng);
    const SatResult sat = sat_box_box(a, b);
    if (std::abs(sat.separation) < 1e-6) continue;  // touching: rounding decides
    const FclCollision fc = fcl_box_collide(a, b);
    if (sat.separation > 0) {
      ++separated;
      EXPECT_FALSE(fc.collided) << "pair " << i;
      const double d = fcl_box_distance(a, b);
      EXPECT_GE(d, sat.separation - 1e-6) << "pair " << i;
      EXPECT_LE(d, sat.separation * std::sqrt(3.0) + 1e-3) << "pair " << i;  // loose sanity bound
    } else {
      ++overlapping;
      EXPECT_TRUE(fc.collided) << "pair " << i;
      const double depth = -sat.separation;
      if (depth > 1e-4) {
        EXPECT_GE(fc.depth, depth * 0.95 - 1e-6) << "pair " << i;
        EXPECT_LE(fc.depth, depth * 1.06 + 1e-6) << "pair " << i;
      }
    }
  }
  EXPECT_GT(separated, 300);
  EXPECT_GT(overlapping, 300);
}

// The exact distance of separated pairs against brute force over surface samples: FCL's GJK
// distance is never above the distance of any pair of sampled surface points.
TEST(SatVersusFcl, FclDistanceIsBelowSampledDistances) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 50; ++i) {
    Box a = testing::random_box(rng), b = testing::random_box(rng);
    b.centre += Eigen::Vector3d(0.4, 0, 0);
    if (sat_box_box(a, b).separation <= 0) continue;
    const double d = fcl_box_distance(a, b);
    double best = 1e9;
    for (const auto& v : a.vertices()) best = std::min(best, point_box_distance(b, v));
    for (const auto& v : b.vertices()) best = std::min(best, point_box_distance(a, v));
    EXPECT_LE(d, best + 1e-6);
    EXPECT_GE(d, sat_box_box(a, b).separation - 1e-6);
  }
}

}  // namespace
}  // namespace ksmc::scene
