// Numbers in scene files (issue #9): NaN and infinity cannot get in (strict JSON has neither;
// literals beyond a double are refused with their line and column), absurd values are refused
// with their JSON path, and the extremes that are accepted give evidence without NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/evidence/evidence.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "s.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

// A scene with one object (members given) and the table 1 m below the camera.
std::string with_object(const std::string& members, const std::string& camera = "") {
  return R"({"camera": {"width": 640, "height": 480, "K": [500, 0, 320, 0, 500, 240, 0, 0, 1])" +
         camera + R"(},
  "table": {"T_sensor_table": {"R": [1,0,0, 0,-1,0, 0,0,-1], "t": [0, 0, 1.0]}},
  "objects": [{"id": "1", )" +
         members + "}]}";
}

const std::string kPose =
    R"("frame": "table", "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.05]})";

TEST(SceneNumbers, LiteralsBeyondADoubleAreLocated) {
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 1e999, 0.05], )" + kPose)),
            "s.json:3:50: invalid JSON: number overflow parsing '1e999' (not a finite double)");
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 0.05, 0.05], "frame": "table",
      "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, -2e308, 0.05]})")),
            "s.json:4:49: invalid JSON: number overflow parsing '-2e308' (not a finite double)");
  // Underflow is not an error: 1e-999 is 0.
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 0.05, 1e-999], )" + kPose)),
            "s.json: objects[0].half_extents[2]: expected a positive number, got 0");
}

TEST(SceneNumbers, NanAndInfinityLiteralsAreSyntaxErrors) {
  for (const char* lit : {"NaN", "nan", "Infinity", "-Infinity", "inf"}) {
    const std::string e = error_of(
        with_object(std::string(R"("half_extents": [0.05, )") + lit + ", 0.05], " + kPose));
    EXPECT_EQ(e.rfind("s.json:3:", 0), 0u) << e;
    EXPECT_NE(e.find("invalid JSON: syntax error"), std::string::npos) << e;
  }
}

TEST(SceneNumbers, AbsurdValuesAreRefusedWithTheirPath) {
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, -0.05, 0.05], )" + kPose)),
            "s.json: objects[0].half_extents[1]: expected a positive number, got -0.05");
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 1e-300, 0.05], )" + kPose)),
            "s.json: objects[0].half_extents[1]: 1e-300 m is out of range (expected [1e-06, "
            "1000] m)");
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 0.05, 5000], )" + kPose)),
            "s.json: objects[0].half_extents[2]: 5000 m is out of range (expected [1e-06, 1000] "
            "m)");
  EXPECT_EQ(error_of(with_object(R"("half_extents": [0.05, 0.05, 0.05], "frame": "table",
      "pose": {"q_wxyz": [1, 0, 0, 0], "t": [1e300, 0, 0.05]})")),
            "s.json: objects[0].pose.t[0]: 1e+300 m is out of range (expected [-1000, 1000] m)");
  EXPECT_EQ(error_of(R"({"table": {"T_sensor_table": {"R": [1,0,0, 0,1,0, 0,0,1],
      "t": [0, 0, 1e5]}}, "objects": []})"),
            "s.json: table.T_sensor_table.t[2]: 100000 m is out of range (expected [-1000, 1000] "
            "m)");
  EXPECT_EQ(
      error_of(R"({"table": {"half_extents": [1e9, 1, 1]}, "objects": []})"),
      "s.json: table.half_extents[0]: 1000000000 m is out of range (expected [1e-06, 1000] m)");
}

TEST(SceneNumbers, AbsurdCamerasAreRefused) {
  const std::string obj = R"("half_extents": [0.05, 0.05, 0.05], )" + kPose;
  const auto cam = [&](const std::string& k, const std::string& extra = "") {
    return error_of(R"({"camera": {"width": 640, "height": 480, "K": )" + k + extra +
                    R"(}, "objects": [{"id": "1", )" + obj + "}]}");
  };
  EXPECT_EQ(cam("[0, 0, 320, 0, 500, 240, 0, 0, 1]"),
            "s.json: camera.K: focal lengths K[0] and K[4] must be positive");
  EXPECT_EQ(cam("[1e300, 0, 320, 0, 500, 240, 0, 0, 1]"),
            "s.json: camera.K[0]: 1e+300 px is out of range (expected [-1e+07, 1e+07] px)");
  EXPECT_EQ(cam("[500, 0, -1e12, 0, 500, 240, 0, 0, 1]"),
            "s.json: camera.K[2]: -1e+12 px is out of range (expected [-1e+07, 1e+07] px)");
  EXPECT_EQ(cam("[500, 0, 320, 0, 500, 240, 0, 0, 1]", R"(, "keypoint_sigma_px": [1e-300, 1])"),
            "s.json: camera.keypoint_sigma_px[0]: 1e-300 px is out of range (expected [1e-06, "
            "1e+06] px)");
  EXPECT_EQ(error_of(with_object(obj + R"(, "proposal_sigma": {"rot_rad": 1e-20})")),
            "s.json: objects[0].proposal_sigma.rot_rad: 1e-20 rad is out of range (expected "
            "[1e-09, 3.2] rad)");
  EXPECT_EQ(error_of(with_object(obj + R"(, "keypoints": {"model": [[0, 0, 0]],
      "image": [[1e30, 2]]})")),
            "s.json: objects[0].keypoints.image[0][0]: 1e+30 px is out of range (expected "
            "[-1e+07, 1e+07] px)");
}

// The accepted extremes: evidence, its explanation and the .db text hold no NaN or infinity.
void expect_finite_evidence(const std::string& objects) {
  const Scene s = parse_scene(
      R"({"table": {"half_extents": [1000, 1000, 1000]}, "objects": [)" + objects + "]}", "s.json");
  const SceneEvidence ev = compute_evidence(s, {}, true);
  for (const auto& p : ev.pairs) {
    EXPECT_TRUE(std::isfinite(p.distance)) << p.a << " " << p.b << " " << p.reason;
    EXPECT_EQ(p.reason.find("nan"), std::string::npos) << p.reason;
    EXPECT_EQ(p.reason.find("inf"), std::string::npos) << p.reason;
  }
  std::vector<std::string> predicates;
  for (const auto& p : scene_predicate_registry()) predicates.push_back(p.name);
  const std::string db = evidence_db_text(s, ev, predicates, "object");
  EXPECT_EQ(db.find("nan"), std::string::npos) << db;
}

TEST(SceneNumbers, ExtremeAcceptedScenesGiveFiniteEvidence) {
  // Largest boxes at the far corners, micrometre boxes touching, a huge box on a tiny one.
  expect_finite_evidence(R"(
    {"id": "1", "half_extents": [1000, 1000, 1000], "frame": "table",
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [1000, -1000, 1000]}},
    {"id": "2", "half_extents": [1000, 1000, 1000], "frame": "table",
     "pose": {"q_wxyz": [0.7071067811865476, 0.7071067811865476, 0, 0], "t": [-1000, 1000, 1000]}},
    {"id": "3", "half_extents": [1e-6, 1e-6, 1e-6], "frame": "table",
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 1e-6]}},
    {"id": "4", "half_extents": [1e-6, 1e-6, 1e-6], "frame": "table",
     "pose": {"q_wxyz": [0.9238795325112867, 0, 0, 0.3826834323650898], "t": [0, 0, 3e-6]}},
    {"id": "5", "half_extents": [1000, 1e-6, 1000], "frame": "table",
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 999.9]}})");
  // Identical boxes in the same place (every SAT axis degenerate in the same way).
  expect_finite_evidence(R"(
    {"id": "1", "half_extents": [0.05, 0.05, 0.05], "frame": "table",
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.05]}},
    {"id": "2", "half_extents": [0.05, 0.05, 0.05], "frame": "table",
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.05]}})");
}

}  // namespace
}  // namespace ksmc::scene
