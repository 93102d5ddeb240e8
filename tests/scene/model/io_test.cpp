// Tests of scene/model/io.cpp: loading, frames, validation errors with JSON paths, round trip.
#include "scene/model/io.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ksmc::scene {
namespace {

const std::string kHead = R"({"format": "ksmc-scene", "version": 1, "units": "m",
  "camera": {"width": 640, "height": 480, "K": [500, 0, 320, 0, 500, 240, 0, 0, 1]},
  "table": {"T_sensor_table": {"R": [1,0,0, 0,-1,0, 0,0,-1], "t": [0, 0, 1.0]},
            "half_extents": [0.5, 0.4, 0.02]},
  "objects": [)";

std::string scene_with(const std::string& objects) { return kHead + objects + "]}"; }

const std::string kCup = R"({"id": "cup-1", "half_extents": [0.04, 0.04, 0.05], "frame": "table",
   "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0.1, 0.2, 0.05]}})";

// The message of the SceneError thrown by parsing `text`.
std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "s.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LoadScene, TableFrameObject) {
  const Scene s = parse_scene(scene_with(kCup), "s.json");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].id, "cup-1");
  EXPECT_EQ(s.objects[0].constant, "Cup_1");
  EXPECT_EQ(s.table.constant, "T");
  EXPECT_TRUE(s.objects[0].pose_table.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.05)));
  EXPECT_DOUBLE_EQ(s.camera.K(0, 2), 320);
  EXPECT_EQ(s.table.half_extents, Eigen::Vector3d(0.5, 0.4, 0.02));
}

TEST(LoadScene, SensorFrameIsTransformedIntoTheTableFrame) {
  // The camera is 1 m above the table looking down (sensor z = -table z): a point 0.9 m in
  // front of the camera is 0.1 m above the table.
  const Scene s = parse_scene(scene_with(R"({"id": "1", "half_extents": [0.05, 0.05, 0.1],
      "pose": {"R": [1,0,0, 0,-1,0, 0,0,-1], "t": [0.2, -0.1, 0.9]}})"),
                              "s.json");
  const Pose& p = s.objects[0].pose_table;
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(0.2, 0.1, 0.1), 1e-12));
  EXPECT_TRUE(p.linear().isIdentity(1e-12));
}

TEST(LoadScene, RoundTrip) {
  const Scene a = parse_scene(scene_with(kCup + "," + R"({"id": "2", "class": "box",
      "half_extents": [0.05, 0.05, 0.1], "pose": {"q_wxyz": [0.9238795325112867, 0, 0,
      0.3826834323650898], "t": [0.2, -0.1, 0.9]}, "keypoints": {"model": [[0.05, 0, 0.1]],
      "image": [[300.5, 200.25]]}})"),
                              "s.json");
  const Scene b = parse_scene(scene_to_json(a), "b.json");
  ASSERT_EQ(b.objects.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_TRUE(a.objects[i].pose_table.matrix().isApprox(b.objects[i].pose_table.matrix(), 1e-12));
    EXPECT_EQ(a.objects[i].half_extents, b.objects[i].half_extents);
  }
  EXPECT_EQ(b.objects[1].cls, "box");
  EXPECT_EQ(b.objects[1].keypoints.image[0], Eigen::Vector2d(300.5, 200.25));
  EXPECT_TRUE(a.table.T_sensor_table.matrix().isApprox(b.table.T_sensor_table.matrix()));
}

TEST(LoadScene, ErrorsNameTheJsonPath) {
  const std::string pose = R"("pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.05]})";
  auto obj = [&](const std::string& body) { return scene_with(kCup + ", {" + body + "}"); };
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table",
                           "pose": {"q_wxyz": [1, 0, 0], "t": [0, 0, 0]})")),
            "s.json: objects[1].pose.q_wxyz: expected 4 numbers, got 3");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0, 0.1], "frame": "table", )" + pose)),
            "s.json: objects[1].half_extents[1]: expected a positive number, got 0");
  EXPECT_EQ(
      error_of(obj(R"("id": "2", "half_extents": [0.1, -1, 0.1], "frame": "table", )" + pose)),
      "s.json: objects[1].half_extents[1]: expected a positive number, got -1");
  EXPECT_EQ(
      error_of(obj(R"("id": "cup-1", "half_extents": [0.1, 0.1, 0.1], "frame": "table", )" + pose)),
      "s.json: objects[1].id: duplicate id \"cup-1\" (also objects[0])");
  EXPECT_EQ(
      error_of(obj(R"("id": "Cup_1", "half_extents": [0.1, 0.1, 0.1], "frame": "table", )" + pose)),
      "s.json: objects[1].id: id \"Cup_1\" maps to the MLN constant Cup_1, as does "
      "objects[0].id: rename one");
  EXPECT_EQ(
      error_of(obj(R"("id": "T", "half_extents": [0.1, 0.1, 0.1], "frame": "table", )" + pose)),
      "s.json: objects[1].id: id \"T\" is the table's id");
  EXPECT_EQ(
      error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "world", )" + pose)),
      "s.json: objects[1].frame: unknown frame \"world\" (expected sensor or table)");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table",
                           "pose": {"R": [1,0,0, 0,1,0, 0,0,1.001], "t": [0, 0, 0]})")),
            "s.json: objects[1].pose.R: not orthonormal (max |R^T R - I| = 0.002, tolerance 1e-6)");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table",
                           "pose": {"R": [1,0,0, 0,1,0, 0,0,-1], "t": [0, 0, 0]})")),
            "s.json: objects[1].pose.R: not a rotation (determinant -1: a reflection)");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table",
                           "pose": {"q_wxyz": [0.5, 0, 0, 0], "t": [0, 0, 0]})")),
            "s.json: objects[1].pose.q_wxyz: not a unit quaternion (norm 0.5, tolerance 1e-6)");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table",
                           "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 1e400, 0]})")),
            "s.json:7:70: invalid JSON: number overflow parsing '1e400' (not a finite double)");
  EXPECT_EQ(
      error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table", )" + pose +
                   R"(, "keypoints": {"model": [[0,0,0],[0,0,0]], "image": [[1,2]]})")),
      "s.json: objects[1].keypoints: model has 2 points but image has 1: they must be "
      "matched one to one");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extent": [0.1, 0.1, 0.1])")),
            "s.json: objects[1].half_extent: unknown member (expected one of: id, class, "
            "half_extents, frame, pose, proposal_sigma, keypoints, score, hypotheses, extra)");
  EXPECT_EQ(error_of(obj(R"("id": 2, "half_extents": [0.1, 0.1, 0.1], )" + pose)),
            "s.json: objects[1].id: expected a string, got a number");
  EXPECT_EQ(error_of(obj(R"("id": "2", "half_extents": [0.1, 0.1, 0.1], "frame": "table")")),
            "s.json: objects[1].pose: missing");
}

TEST(LoadScene, FileLevelErrors) {
  EXPECT_EQ(error_of("{\"objects\": [}"),
            "s.json:1:14: invalid JSON: syntax error while parsing "
            "value - unexpected '}'; expected '[', '{', or a literal");
  EXPECT_EQ(error_of(R"({"objects": 3})"), "s.json: objects: expected an array of objects");
  EXPECT_EQ(error_of(R"({})"), "s.json: objects: missing");
  EXPECT_EQ(error_of(R"({"objects": [], "units": "mm"})"),
            "s.json: units: units \"mm\" not supported yet (only \"m\")");
  EXPECT_EQ(error_of(R"({"objects": [{"id": "1", "half_extents": [1, 1, 1],
                       "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0]}}]})"),
            "s.json: objects[0].frame: pose in the sensor frame but the scene has no "
            "table.T_sensor_table");
  EXPECT_EQ(error_of(R"({"objects": [], "ground_truth": {"hidden": ["7"]}})"),
            "s.json: ground_truth.hidden[0]: unknown id \"7\"");
  EXPECT_THROW(load_scene("/nonexistent/x.json"), SceneError);
}

TEST(LoadScene, EvidenceOnlyScenesNeedNoCamera) {
  const Scene s = parse_scene(R"({"objects": [{"id": "1", "frame": "table",
      "half_extents": [0.1, 0.1, 0.1], "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.1]}}]})",
                              "s.json");
  EXPECT_FALSE(s.has_camera);
  EXPECT_EQ(s.table.id, "T");
}

}  // namespace
}  // namespace ksmc::scene
