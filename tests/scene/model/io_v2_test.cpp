// Scene format version 2 (SCENE_FORMAT.md, "Version 2"): camera rigs, views, depth, scores,
// hypotheses, extra, the looser ground truth; located errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

// A stereo + depth scene; `objects` and `top` replace parts of it.
std::string v2_scene(
    const std::string& keypoints =
        R"("keypoints": {"model": [[0.05, 0.03, 0.10], [-0.04, 0.03, -0.02]],
                 "views": {"left": [[341.2, 201.7], [305.9, 244.1]], "right": [[262.4, 201.9], null]},
                 "depth_m": [0.903, null]},)",
    const std::string& cameras = R"(
  "cameras": [
    {"id": "left",  "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]},
    {"id": "right", "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1],
     "T_sensor_camera": {"R": [1,0,0, 0,1,0, 0,0,1], "t": [0.12, 0, 0]}}
  ],
  "depth": {"camera": "left", "sigma_m": {"c0": 0.0005, "c2": 0.0014}},)",
    const std::string& pose = R"({"q_wxyz": [1, 0, 0, 0], "t": [0.05, 0.12, 0.90]})",
    const std::string& version = "2") {
  return R"({"format": "ksmc-scene", "version": )" + version + R"(, "units": "m",)" + cameras +
         R"(
  "table": {"T_sensor_table": {"R": [1,0,0, 0,-0.8660254,-0.5, 0,0.5,-0.8660254], "t": [0, 0.35, 0.95]}},
  "objects": [
    {"id": "1", "class": "cereal", "half_extents": [0.095, 0.03, 0.15],
     "pose": )" +
         pose + R"(, "score": 0.93,
     "hypotheses": [{"pose": {"q_wxyz": [0, 1, 0, 0], "t": [0.05, 0.12, 0.91]}, "score": 0.41}],
     )" + keypoints +
         R"(
     "extra": {"detector": "my-estimator", "anything": [1, 2, 3]}}
  ],
  "ground_truth": {"false": [], "hidden": [], "occluded": ["1"]},
  "extra": {"recorded_at": "2026-12-16T10:00:00Z"}
})";
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_scene(text, "s.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneV2, ReadsRigViewsDepthScoresHypotheses) {
  const Scene s = parse_scene(v2_scene(), "s.json");
  EXPECT_EQ(s.version, 2);
  ASSERT_EQ(s.num_cameras(), 2u);
  EXPECT_EQ(s.camera.id, "left");
  EXPECT_EQ(s.camera_at(1).id, "right");
  EXPECT_DOUBLE_EQ(s.camera_at(1).T_sensor_camera.translation().x(), 0.12);
  ASSERT_TRUE(s.depth.has_value());
  EXPECT_EQ(s.depth->camera, 0u);
  EXPECT_NEAR(s.depth->sigma_m(1.0), 0.0019, 1e-12);
  const SceneObject& o = s.objects[0];
  EXPECT_EQ(o.keypoints.image[1], Eigen::Vector2d(305.9, 244.1));
  ASSERT_EQ(o.keypoints.other_views.size(), 1u);
  EXPECT_EQ(o.keypoints.other_views[0][0], Eigen::Vector2d(262.4, 201.9));
  EXPECT_TRUE(std::isnan(o.keypoints.other_views[0][1].x()));
  EXPECT_DOUBLE_EQ(o.keypoints.depth_m[0], 0.903);
  EXPECT_TRUE(std::isnan(o.keypoints.depth_m[1]));
  EXPECT_EQ(o.keypoints.num_observations(), 4u);  // 2 left + 1 right + 1 depth
  ASSERT_TRUE(o.score.has_value());
  EXPECT_DOUBLE_EQ(*o.score, 0.93);
  ASSERT_EQ(o.hypotheses.size(), 1u);
  EXPECT_DOUBLE_EQ(*o.hypotheses[0].score, 0.41);
  // Hypotheses are read in the object's frame (sensor) and kept in the table frame.
  const Eigen::Vector3d t_sensor =
      s.table.T_sensor_table * o.hypotheses[0].pose_table.translation();
  EXPECT_NEAR(t_sensor.z(), 0.91, 1e-9);
  EXPECT_NE(o.extra_json.find("my-estimator"), std::string::npos);
  EXPECT_NE(s.extra_json.find("recorded_at"), std::string::npos);
  // The looser ground truth: no support means "not labelled"; other members kept with a warning.
  ASSERT_TRUE(s.ground_truth.has_value());
  EXPECT_FALSE(s.ground_truth->support_labelled);
  ASSERT_EQ(s.ground_truth->other_members.size(), 1u);
  EXPECT_EQ(s.ground_truth->other_members[0].first, "occluded");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("ground_truth.occluded"), std::string::npos);
}

TEST(SceneV2, RoundTripsThroughJson) {
  const Scene a = parse_scene(v2_scene(), "s.json");
  const std::string text = scene_to_json(a);
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  const Scene b = parse_scene(text, "back.json");
  EXPECT_EQ(scene_to_json(b), text);
  EXPECT_EQ(b.objects[0].keypoints.num_observations(), 4u);
  EXPECT_EQ(b.objects[0].hypotheses.size(), 1u);
  EXPECT_FALSE(b.ground_truth->support_labelled);
  EXPECT_NE(text.find("my-estimator"), std::string::npos);
}

TEST(SceneV2, VersionOneStaysVersionOne) {
  const std::string v1 = R"({"format": "ksmc-scene", "version": 1,
    "camera": {"width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]},
    "table": {"T_sensor_table": {"R": [1,0,0, 0,-0.8660254,-0.5, 0,0.5,-0.8660254], "t": [0, 0.35, 0.95]}},
    "objects": [{"id": "1", "half_extents": [0.05, 0.05, 0.05],
                 "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0.0, 0.1, 0.9]},
                 "keypoints": {"model": [[0.05, 0, 0]], "image": [[320, 240]]}}],
    "ground_truth": {"false": [], "hidden": []}})";
  const Scene s = parse_scene(v1, "v1.json");
  EXPECT_EQ(s.version, 1);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_TRUE(s.ground_truth->support_labelled);  // version 1: no support = no support edges
  const std::string text = scene_to_json(s);
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
  EXPECT_NE(text.find("\"camera\""), std::string::npos);
  EXPECT_EQ(text.find("\"cameras\""), std::string::npos);
  // Version 1 keeps its strict ground truth and refuses version-2 members.
  std::string strict = v1;
  strict.replace(strict.find("\"hidden\": []"), 12, "\"hidden\": [], \"occluded\": []");
  EXPECT_NE(error_of(strict).find("ground_truth.occluded: unknown member"), std::string::npos);
  std::string scored = v1;
  scored.replace(scored.find("\"half_extents\""), 0, "\"score\": 0.5, ");
  EXPECT_EQ(error_of(scored),
            "s.json: objects[0].score: a version-2 member in a file that says \"version\": 1 "
            "(write 2)");
}

TEST(SceneV2, LocatedErrors) {
  // An object behind a camera that sees it.
  EXPECT_EQ(error_of(v2_scene(
                R"("keypoints": {"model": [[0.05, 0.03, 0.10], [-0.04, 0.03, -0.02]],
                 "views": {"right": [[262.4, 201.9], null]}},)",
                R"( "cameras": [
    {"id": "left",  "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]},
    {"id": "right", "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1],
     "T_sensor_camera": {"R": [1,0,0, 0,1,0, 0,0,1], "t": [0.12, 0, 0]}}],)",
                R"({"q_wxyz": [1, 0, 0, 0], "t": [0.05, 0.12, -0.5]})")),
            "s.json: objects[0].pose: the object is behind camera \"right\" (its centre at z = "
            "-0.5 m in that camera's frame) but the camera sees its keypoints");
  // A camera id that does not exist.
  EXPECT_EQ(error_of(v2_scene(R"("keypoints": {"model": [[0.05, 0.03, 0.10]],
                 "views": {"middle": [[341.2, 201.7]]}},)")),
            "s.json: objects[0].keypoints.views.middle: unknown camera id \"middle\" (cameras: "
            "left, right)");
  // Views of the wrong length.
  EXPECT_EQ(error_of(v2_scene(R"("keypoints": {"model": [[0.05, 0.03, 0.10], [0, 0, 0.15]],
                 "views": {"left": [[341.2, 201.7]]}},)")),
            "s.json: objects[0].keypoints.views.left: expected 2 entries (one per model point, "
            "null where unseen), got 1");
  // A depth without a depth section.
  EXPECT_EQ(error_of(v2_scene(R"("keypoints": {"model": [[0.05, 0.03, 0.10]],
                 "depth_m": [0.9]},)",
                              R"( "cameras": [
    {"id": "left",  "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]}],)")),
            "s.json: objects[0].keypoints.depth_m: measured depths but the scene has no `depth` "
            "section (its camera and noise)");
  // A non-identity T_sensor_camera on camera 0.
  EXPECT_EQ(error_of(v2_scene(R"("keypoints": {"model": [[0.05, 0.03, 0.10]],
                 "views": {"left": [[341.2, 201.7]]}},)",
                              R"( "cameras": [
    {"id": "left",  "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1],
     "T_sensor_camera": {"R": [1,0,0, 0,1,0, 0,0,1], "t": [0.01, 0, 0]}}],)")),
            "s.json: cameras[0].T_sensor_camera: must be the identity for cameras[0] (its frame is "
            "the sensor frame)");
  // The depth camera must exist; ids must be unique; camera and cameras exclude each other.
  EXPECT_NE(error_of(v2_scene(R"()", R"( "cameras": [
    {"id": "left",  "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]}],
  "depth": {"camera": "kinect", "sigma_m": {"c0": 0.0005, "c2": 0.0014}},)"))
                .find("s.json: depth.camera: unknown camera id \"kinect\""),
            std::string::npos);
  EXPECT_NE(error_of(v2_scene(R"()", R"( "cameras": [
    {"id": "a", "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]},
    {"id": "a", "width": 640, "height": 480, "K": [525,0,319.5, 0,525,239.5, 0,0,1]}],)"))
                .find("s.json: cameras[1].id: duplicate camera id \"a\""),
            std::string::npos);
  EXPECT_NE(error_of(v2_scene(R"()", R"( "camera": {"width": 640, "height": 480,
    "K": [525,0,319.5, 0,525,239.5, 0,0,1]}, "cameras": [],)"))
                .find("s.json: cameras: a scene has `camera` or `cameras`, not both"),
            std::string::npos);
  // A score outside [0, 1].
  std::string bad_score = v2_scene();
  bad_score.replace(bad_score.find("0.93"), 4, "1.5");
  EXPECT_NE(error_of(bad_score).find("s.json: objects[0].score: 1.5"), std::string::npos);
}

TEST(SceneV2, WarnsAboutEmptyScenes) {
  const std::string none = R"({"format": "ksmc-scene", "version": 2, "objects": []})";
  const Scene s = parse_scene(none, "e.json");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], "the scene has no objects");
  const Scene u = parse_scene(v2_scene(R"()"), "u.json");
  bool found = false;
  for (const auto& w : u.warnings) found = found || w.find("no object has an observation") == 0;
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace ksmc::scene
