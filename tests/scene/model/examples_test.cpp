// The example scenes (examples/scenes, written by scripts/make_example_scenes.py) load, give the
// evidence their design says, and their keypoints reproject onto their image points.
#include <gtest/gtest.h>

#include <string>

#include "scene/evidence/evidence.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

const std::string kScenes = std::string(KSMC_SOURCE_DIR) + "/examples/scenes/";

// Body index of an object id (0 = the table).
std::size_t body(const Scene& s, const std::string& id) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].id == id) return i + 1;
  ADD_FAILURE() << "no object " << id;
  return 0;
}

TEST(ExampleScenes, Fig1EvidenceIsThePapers) {
  const Scene s = load_scene(kScenes + "fig1.scene.json");
  ASSERT_EQ(s.objects.size(), 6u);
  const SceneEvidence ev = compute_evidence(s, {});
  const std::size_t T = 0, o1 = body(s, "1"), o2 = body(s, "2"), o3 = body(s, "3"),
                    o4 = body(s, "4"), o5 = body(s, "5"), o6 = body(s, "6");
  // Paper, section "Evidence Predicates" on Fig. 1-b.
  for (std::size_t o : {o1, o2, o3, o5}) EXPECT_TRUE(ev.stable[o]) << o;
  for (std::size_t o : {o4, o6}) EXPECT_FALSE(ev.stable[o]) << o;
  EXPECT_TRUE(ev.at(ev.contact, o2, o3));
  EXPECT_TRUE(ev.at(ev.contact, o3, o4));
  EXPECT_TRUE(ev.at(ev.contact, o4, T));
  EXPECT_FALSE(ev.at(ev.contact, o4, o5));
  EXPECT_FALSE(ev.at(ev.contact, o2, o5));
  for (std::size_t o : {o1, o2, o3}) EXPECT_TRUE(ev.at(ev.contact, o, T)) << o;
  // Intersection only between 1 and 6.
  for (std::size_t a = 0; a < ev.num_bodies; ++a)
    for (std::size_t b = 0; b < ev.num_bodies; ++b)
      EXPECT_EQ(ev.at(ev.intersect, a, b), (a == o1 && b == o6) || (a == o6 && b == o1))
          << a << " " << b;
  EXPECT_TRUE(ev.at(ev.higher, o5, o2));
  EXPECT_TRUE(ev.at(ev.higher, o4, o2));
  EXPECT_TRUE(ev.at(ev.higher, o4, o3));
  EXPECT_FALSE(ev.at(ev.higher, o2, o3));
  EXPECT_FALSE(ev.at(ev.higher, o3, o2));
  // hover only for 5.
  for (std::size_t o = 0; o < ev.num_bodies; ++o) EXPECT_EQ(ev.hover[o] != 0, o == o5) << o;
}

TEST(ExampleScenes, SmallScenes) {
  {
    const SceneEvidence ev = compute_evidence(load_scene(kScenes + "stack2.scene.json"), {});
    EXPECT_TRUE(ev.at(ev.contact, 0, 1));
    EXPECT_TRUE(ev.at(ev.contact, 1, 2));
    EXPECT_FALSE(ev.at(ev.contact, 0, 2));
    EXPECT_TRUE(ev.at(ev.higher, 2, 1));
    EXPECT_TRUE(ev.stable[2]);
  }
  {
    const Scene s = load_scene(kScenes + "lone.scene.json");
    EXPECT_EQ(s.objects[0].constant, "Mug");
    const SceneEvidence ev = compute_evidence(s, {});
    EXPECT_TRUE(ev.at(ev.contact, 0, 1));
    EXPECT_FALSE(ev.hover[1]);
  }
  {
    const SceneEvidence ev = compute_evidence(load_scene(kScenes + "sunk.scene.json"), {});
    EXPECT_TRUE(ev.at(ev.intersect, 0, 1));
    EXPECT_FALSE(ev.at(ev.contact, 0, 1));
  }
}

TEST(ExampleScenes, KeypointsReprojectWithinTheNoise) {
  for (const char* name : {"fig1", "stack2", "lone", "sunk"}) {
    const Scene s = load_scene(kScenes + name + ".scene.json");
    for (const SceneObject& o : s.objects) {
      ASSERT_GE(o.keypoints.model.size(), 12u) << name << " " << o.id;
      double sq = 0;
      for (std::size_t k = 0; k < o.keypoints.model.size(); ++k) {
        const Eigen::Vector3d p = s.table.T_sensor_table * (o.pose_table * o.keypoints.model[k]);
        const Eigen::Vector3d uvw = s.camera.K * p;
        sq += (uvw.head<2>() / uvw.z() - o.keypoints.image[k]).squaredNorm();
      }
      const double rms = std::sqrt(sq / static_cast<double>(o.keypoints.model.size()));
      EXPECT_LT(rms, 1.2) << name << " " << o.id;  // 0.5 px per axis: ~0.7 px
      EXPECT_GT(rms, 0.2) << name << " " << o.id;  // the noise is there
    }
  }
}

}  // namespace
}  // namespace ksmc::scene
