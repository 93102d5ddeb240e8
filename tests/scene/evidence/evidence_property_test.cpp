// Property tests of scene/evidence/evidence.cpp on random scenes: symmetry, contact and intersect
// exclusive, hover consistent with the pairs, higher irreflexive and asymmetric (rules r1-r6
// hold by construction).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "scene/evidence/evidence.hpp"
#include "tests/scene/test_boxes.hpp"

namespace ksmc::scene {
namespace {

Scene random_scene(std::mt19937_64& rng, int objects) {
  Scene s;
  std::uniform_real_distribution<double> xy(-0.2, 0.2), z(0.0, 0.25), h(0.02, 0.08);
  for (int i = 0; i < objects; ++i) {
    SceneObject o;
    o.id = o.constant = std::to_string(i);
    o.half_extents = {h(rng), h(rng), h(rng)};
    o.pose_table = Pose::Identity();
    // Half of the boxes upright (stable), half at random orientations.
    if (i % 2 == 0) o.pose_table.linear() = testing::random_rotation(rng);
    o.pose_table.translation() = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
    s.objects.push_back(o);
  }
  return s;
}

TEST(EvidenceProperties, RandomScenes) {
  std::mt19937_64 rng(424242);
  std::size_t contacts = 0, intersects = 0, hovers = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Scene s = random_scene(rng, 8);
    const SceneEvidence ev = compute_evidence(s, {});
    const std::size_t n = ev.num_bodies;
    ASSERT_EQ(n, 9u);
    ASSERT_EQ(ev.pairs.size(), n * (n - 1) / 2);
    EXPECT_TRUE(ev.stable[0]);
    EXPECT_FALSE(ev.hover[0]);
    for (std::size_t a = 0; a < n; ++a) {
      EXPECT_FALSE(ev.at(ev.contact, a, a));
      EXPECT_FALSE(ev.at(ev.intersect, a, a));
      EXPECT_FALSE(ev.at(ev.higher, a, a));
      bool touched = false;
      for (std::size_t b = 0; b < n; ++b) {
        EXPECT_EQ(ev.at(ev.contact, a, b), ev.at(ev.contact, b, a));
        EXPECT_EQ(ev.at(ev.intersect, a, b), ev.at(ev.intersect, b, a));
        EXPECT_FALSE(ev.at(ev.contact, a, b) && ev.at(ev.intersect, a, b));
        EXPECT_FALSE(ev.at(ev.higher, a, b) && ev.at(ev.higher, b, a));
        touched = touched || ev.at(ev.contact, a, b) || ev.at(ev.intersect, a, b);
        contacts += ev.at(ev.contact, a, b);
        intersects += ev.at(ev.intersect, a, b);
      }
      if (a > 0) {
        EXPECT_EQ(ev.hover[a] != 0, !touched);
      }
      hovers += ev.hover[a];
    }
    for (const PairEvidence& p : ev.pairs) {
      EXPECT_LT(p.a, p.b);
      EXPECT_EQ(p.contact, ev.at(ev.contact, p.a, p.b));
      if (p.contact) {
        EXPECT_NE(p.kind, ContactKind::None);
      }
      if (p.intersect) {
        EXPECT_LE(p.distance, 0.0);
      }
      if (p.distance > 0.005) {
        EXPECT_FALSE(p.contact);
      }
    }
  }
  // The random scenes exercise every outcome.
  EXPECT_GT(contacts, 50u);
  EXPECT_GT(intersects, 200u);
  EXPECT_GT(hovers, 50u);
}

TEST(EvidenceProperties, ExplainDoesNotChangeTheEvidence) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const Scene s = random_scene(rng, 6);
    const SceneEvidence a = compute_evidence(s, {}, false);
    const SceneEvidence b = compute_evidence(s, {}, true);
    EXPECT_EQ(a.contact, b.contact);
    EXPECT_EQ(a.intersect, b.intersect);
    EXPECT_EQ(a.higher, b.higher);
    EXPECT_EQ(a.hover, b.hover);
    for (const auto& p : b.pairs) EXPECT_FALSE(p.reason.empty());
  }
}

// Renumbering the objects renumbers the evidence and changes nothing else.
TEST(EvidenceProperties, ObjectOrderDoesNotMatter) {
  std::mt19937_64 rng(5150);
  for (int trial = 0; trial < 50; ++trial) {
    const Scene s = random_scene(rng, 7);
    std::vector<std::size_t> perm(s.objects.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Scene t = s;
    for (std::size_t i = 0; i < perm.size(); ++i) t.objects[i] = s.objects[perm[i]];
    const SceneEvidence a = compute_evidence(s, {}), b = compute_evidence(t, {});
    auto body = [&perm](std::size_t i) { return i == 0 ? 0 : perm[i - 1] + 1; };  // t -> s
    for (std::size_t i = 0; i < b.num_bodies; ++i) {
      EXPECT_EQ(b.stable[i], a.stable[body(i)]);
      EXPECT_EQ(b.hover[i], a.hover[body(i)]);
      for (std::size_t j = 0; j < b.num_bodies; ++j) {
        EXPECT_EQ(b.at(b.contact, i, j), a.at(a.contact, body(i), body(j)));
        EXPECT_EQ(b.at(b.intersect, i, j), a.at(a.intersect, body(i), body(j)));
        EXPECT_EQ(b.at(b.higher, i, j), a.at(a.higher, body(i), body(j)));
      }
    }
  }
}

}  // namespace
}  // namespace ksmc::scene
