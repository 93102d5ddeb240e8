// Tests of scene/datasets/bop_import.cpp: mm -> m, model origins off the box centre, the table
// frame (from cam_R_w2c/cam_t_w2c, from the lowest object, given), visibility, the real samples in
// tests/data/bop_samples (copies of ../shared/bop_samples), and one test per malformed variant in
// tests/data/bop/ (located errors).
#include "scene/datasets/bop_import.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene/analysis/analyze.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(KSMC_SOURCE_DIR) + "/tests/data/bop/";
const std::string kSamples = std::string(KSMC_SOURCE_DIR) + "/tests/data/bop_samples/";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The base set (tests/data/bop/base), named by file name only, as messages show them.
BopFiles base_files() {
  BopFiles f;
  f.scene_gt = {"scene_gt.json", slurp(kData + "base/scene_gt.json")};
  f.scene_camera = {"scene_camera.json", slurp(kData + "base/scene_camera.json")};
  f.models_info = {"models_info.json", slurp(kData + "base/models_info.json")};
  f.scene_gt_info = {"scene_gt_info.json", slurp(kData + "base/scene_gt_info.json")};
  return f;
}

BopImportOptions with_size() {
  BopImportOptions o;
  o.width = 640;
  o.height = 480;
  return o;
}

std::string error_of(const BopFiles& files, const BopImportOptions& options = with_size()) {
  try {
    (void)import_bop(files, options);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

std::size_t body(const Scene& s, const std::string& id) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].id == id) return i + 1;
  ADD_FAILURE() << "no object " << id;
  return 0;
}

// A single-instance image with pose (R, t in mm) of model `model_json`, camera 1 m above the
// world origin looking down (world z = table normal).
BopFiles one_object(const std::string& model_json, const std::string& R, const std::string& t) {
  BopFiles f = base_files();
  f.scene_gt.text = R"({"3": [{"obj_id": 1, "cam_R_m2c": )" + R + R"(, "cam_t_m2c": )" + t + "}]}";
  f.models_info.text = R"({"1": )" + model_json + "}";
  f.scene_gt_info = {};
  return f;
}

TEST(BopImport, BaseSetIsAStackOnTheTable) {
  const BopImport r = import_bop(base_files(), with_size());
  const Scene& s = r.scene;
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(r.image_id, "3");
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
  // mm -> m; the table frame is the world frame (cam_R_w2c/cam_t_w2c).
  EXPECT_TRUE(s.objects[0].half_extents.isApprox(Eigen::Vector3d(0.05, 0.05, 0.05)));
  EXPECT_TRUE(s.objects[0].pose_table.translation().isApprox(Eigen::Vector3d(0, 0, 0.05), 1e-12));
  // Model 2 has its origin at the bottom face (min_z = 0): the box centre is 30 mm above it.
  EXPECT_TRUE(s.objects[1].half_extents.isApprox(Eigen::Vector3d(0.04, 0.03, 0.03)));
  EXPECT_NEAR(s.objects[1].pose_table.translation().z(), 0.13, 1e-12);
  EXPECT_TRUE(s.objects[1].pose_table.linear().isIdentity(1e-12));
  EXPECT_EQ(s.objects[1].cls, "obj_000002");
  EXPECT_EQ(s.objects[1].id, "1");  // the ground-truth instance index
  EXPECT_TRUE(s.has_camera);
  EXPECT_DOUBLE_EQ(s.camera.K(0, 0), 500);
  EXPECT_EQ(s.camera.width, 640);
  // The table is the world frame and covers the footprint (50 mm) plus the margin.
  EXPECT_TRUE(s.table.T_sensor_table.translation().isApprox(Eigen::Vector3d(0, 0, 1.0)));
  EXPECT_NEAR(s.table.half_extents.x(), 0.15, 1e-12);
  const SceneEvidence ev = compute_evidence(s, {});
  const std::size_t a = body(s, "0"), b = body(s, "1");
  EXPECT_TRUE(ev.at(ev.contact, 0, a));
  EXPECT_TRUE(ev.at(ev.contact, a, b));
  EXPECT_FALSE(ev.at(ev.contact, 0, b));
  EXPECT_TRUE(ev.at(ev.higher, b, a));
  EXPECT_TRUE(ev.stable[a] && ev.stable[b]);
}

TEST(BopImport, ModelOriginOffsetIsRotatedWithTheModel) {
  // A model whose origin is a corner of its box (min = 0): centre c = size/2 = (10, 20, 30) mm.
  // R_m2c = 90 deg about the camera z axis: (x, y, z) -> (-y, x, z).
  const std::string model = R"({"min_x": 0, "min_y": 0, "min_z": 0, "size_x": 20,
                                "size_y": 40, "size_z": 60})";
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;  // the table frame = the camera frame
  const Scene s =
      import_bop(one_object(model, "[0, -1, 0, 1, 0, 0, 0, 0, 1]", "[100, 200, 1000]"), o).scene;
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_TRUE(
      s.objects[0].pose_table.translation().isApprox(Eigen::Vector3d(0.08, 0.21, 1.03), 1e-12));
  EXPECT_TRUE(s.objects[0].half_extents.isApprox(Eigen::Vector3d(0.01, 0.02, 0.03)));
  // The same model centred at its origin: the box centre is t itself.
  const std::string centred = R"({"min_x": -10, "min_y": -20, "min_z": -30, "size_x": 20,
                                  "size_y": 40, "size_z": 60})";
  const Scene c =
      import_bop(one_object(centred, "[0, -1, 0, 1, 0, 0, 0, 0, 1]", "[100, 200, 1000]"), o).scene;
  EXPECT_TRUE(
      c.objects[0].pose_table.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 1.0), 1e-12));
}

TEST(BopImport, MaxInsteadOfSizeGivesTheSameBox) {
  const std::string with_max = R"({"min_x": 0, "min_y": 0, "min_z": 0, "max_x": 20,
                                   "max_y": 40, "max_z": 60})";
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;
  const Scene s =
      import_bop(one_object(with_max, "[1,0,0, 0,1,0, 0,0,1]", "[0, 0, 1000]"), o).scene;
  EXPECT_TRUE(s.objects[0].pose_table.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 1.03)));
}

TEST(BopImport, RealModelOriginsOffTheCentre) {
  // haberger/render_tracebot: models 3, 4 and 8 do not have their origin at the box centre.
  BopFiles f = one_object("{}", "[1,0,0, 0,1,0, 0,0,1]", "[0, 0, 1000]");
  f.models_info = read_bop_file(kSamples + "haberger_render_tracebot_models_info.json");
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;
  for (int id : {3, 4, 8}) {
    f.scene_gt.text = R"({"3": [{"obj_id": )" + std::to_string(id) +
                      R"(, "cam_R_m2c": [1,0,0, 0,1,0, 0,0,1], "cam_t_m2c": [0, 0, 1000]}]})";
    const Scene s = import_bop(f, o).scene;
    const Eigen::Vector3d c = s.objects[0].pose_table.translation() - Eigen::Vector3d(0, 0, 1);
    EXPECT_GT(c.norm(), 0.003) << "model " << id;  // the box centre is off the origin
  }
  // Model 4: min_z -51.445, size_z 48.233 -> centre z -27.329 mm.
  f.scene_gt.text = R"({"3": [{"obj_id": 4, "cam_R_m2c": [1,0,0, 0,1,0, 0,0,1],
                        "cam_t_m2c": [0, 0, 1000]}]})";
  const Scene s = import_bop(f, o).scene;
  EXPECT_NEAR(s.objects[0].pose_table.translation().z(), 1.0 - 0.0273285, 1e-6);
  EXPECT_NEAR(s.objects[0].half_extents.z(), 0.0241166, 1e-6);
}

TEST(BopImport, TableFromAnOptionInsteadOfTheWorldFrame) {
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;
  o.T_sensor_table.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  o.T_sensor_table.translation() << 0, 0, 1.1;  // the table 10 cm lower than world z = 0
  const BopImport r = import_bop(base_files(), o);
  EXPECT_NEAR(r.scene.objects[0].pose_table.translation().z(), 0.15, 1e-12);
  EXPECT_TRUE(r.scene.table.T_sensor_table.isApprox(o.T_sensor_table));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "no box touches the table plane: the lowest is 100.0 mm above it "
            "(--table-from-lowest puts the plane under the lowest object)");
}

TEST(BopImport, BoxesFarFromTheTableAreRefused) {
  // Within range in the camera frame (< 1e6 mm), 1.9 km from the table origin.
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;
  o.T_sensor_table.translation() << 0, 0, -999;
  EXPECT_EQ(error_of(one_object(R"({"min_x": -1, "min_y": -1, "min_z": -1, "size_x": 2,
                                    "size_y": 2, "size_z": 2})",
                                "[1,0,0, 0,1,0, 0,0,1]", "[0, 0, 900000]"),
                     o),
            "scene_gt.json: 3[0]: in the table frame the box centre is out of range (|t| <= 1000 m "
            "per axis)");
}

TEST(BopImport, TableFromTheLowestObjectWithoutWorldFrame) {
  // The camera looks at the table at 30 deg from above, with no cam_R_w2c; the boxes share their
  // z axis with the table normal. The importer finds the normal and the plane under the boxes.
  const double a = 30.0 * std::numbers::pi / 180;
  Pose T_ct = Pose::Identity();  // table -> camera
  T_ct.linear() = (Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  T_ct.translation() << 0.02, -0.1, 0.8;
  std::string gt = R"({"3": [)";
  const double yaw[3] = {0.3, -1.1, 2.0};
  const Eigen::Vector3d pos[3] = {{0.1, 0.05, 0.05}, {-0.1, 0.0, 0.03}, {0.0, -0.12, 0.05}};
  for (int i = 0; i < 3; ++i) {
    Pose m = Pose::Identity();  // model (centred, 100 x 60 x {100, 60, 100} mm) in the table
    m.linear() = Eigen::AngleAxisd(yaw[i], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    m.translation() = pos[i];
    const Pose c = T_ct * m;
    std::string R, t;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R += (R.empty() ? "" : ", ") + std::to_string(c.linear()(r, k));
    for (int r = 0; r < 3; ++r)
      t += (t.empty() ? "" : ", ") + std::to_string(c.translation()(r) * 1000);
    gt += std::string(i ? ", " : "") + R"({"obj_id": )" + std::to_string(i == 1 ? 2 : 1) +
          R"(, "cam_R_m2c": [)" + R + R"(], "cam_t_m2c": [)" + t + "]}";
  }
  BopFiles f = base_files();
  f.scene_gt.text = gt + "]}";
  f.scene_camera.text = R"({"3": {"cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1]}})";
  f.models_info.text = R"({"1": {"min_x": -50, "min_y": -30, "min_z": -50, "size_x": 100,
      "size_y": 60, "size_z": 100}, "2": {"min_x": -50, "min_y": -30, "min_z": -30,
      "size_x": 100, "size_y": 60, "size_z": 60}})";
  f.scene_gt_info = {};
  EXPECT_EQ(error_of(f),
            "scene_camera.json: 3: no cam_R_w2c/cam_t_w2c for the table frame: take it from the "
            "lowest object (--table-from-lowest) or give it (--table-transform)");
  BopImportOptions o = with_size();
  o.table = BopTableSource::Lowest;
  const BopImport r = import_bop(f, o);
  EXPECT_EQ(r.table_source, "lowest object, normal from the box axes (3 of 3 objects aligned)");
  EXPECT_TRUE(r.warnings.empty());
  const Eigen::Vector3d n = r.scene.table.T_sensor_table.linear().col(2);
  EXPECT_NEAR(n.dot(T_ct.linear().col(2)), 1.0, 1e-5);  // float-rounded input (6 digits)
  const SceneEvidence ev = compute_evidence(r.scene, {});
  for (std::size_t i = 1; i <= 3; ++i) {
    EXPECT_TRUE(ev.at(ev.contact, 0, i)) << i;
    EXPECT_TRUE(ev.stable[i]) << i;
    EXPECT_NEAR(r.scene.objects[i - 1].pose_table.translation().z(), pos[i - 1].z(), 1e-4);
  }
}

TEST(BopImport, VisibilityLeavesOutHiddenInstances) {
  BopFiles f = base_files();
  BopImportOptions o = with_size();
  o.min_visib_fract = 0.9;
  const BopImport r = import_bop(f, o);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_EQ(r.scene.objects[0].id, "1");
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0],
            "scene_gt.json: 3[0]: instance 0 (obj_id 1) left out: visib_fract 0.800 < 0.9");
  // Without the cube under it, the box hovers 100 mm above world z = 0.
  EXPECT_EQ(r.warnings[1],
            "no box touches the table plane: the lowest is 100.0 mm above it "
            "(--table-from-lowest puts the plane under the lowest object)");
  EXPECT_NE(r.scene.provenance_json.find(R"("visib_fract":1.0)"), std::string::npos);
  f.scene_gt_info = {};
  EXPECT_EQ(error_of(f, o), "min_visib_fract needs scene_gt_info.json (visib_fract)");
}

TEST(BopImport, UnboxableModelsFailOrAreLeftOut) {
  BopFiles f = base_files();
  f.models_info.text = R"({"1": {"diameter": 173.2, "min_x": -50, "min_y": -50, "min_z": -50,
      "size_x": 100, "size_y": 100, "size_z": 100}, "2": {"diameter": 100}})";
  EXPECT_EQ(error_of(f),
            "models_info.json: 2.min_x: missing (a box needs min_x and size_x, or max_x)");
  BopImportOptions o = with_size();
  o.skip_unboxable = true;
  const BopImport r = import_bop(f, o);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "scene_gt.json: 3[1]: instance 1 (obj_id 2) left out: models_info.json: 2.min_x: "
            "missing (a box needs min_x and size_x, or max_x)");
}

TEST(BopImport, FlatAndRoundModelsGiveWarnings) {
  const std::string flat = R"({"diameter": 50, "min_x": -20, "min_y": -20, "min_z": 0,
                               "size_x": 40, "size_y": 40, "size_z": 0})";
  BopImportOptions o = with_size();
  o.table = BopTableSource::Given;
  const BopImport r = import_bop(one_object(flat, "[1,0,0, 0,1,0, 0,0,1]", "[0, 0, 1000]"), o);
  EXPECT_NEAR(r.scene.objects[0].half_extents.z(), 0.0005, 1e-15);
  ASSERT_GE(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "models_info.json: 1: size_z is 0 mm (a flat model): the box is 1 mm thick");
  const std::string ball = R"({"diameter": 60, "min_x": -30, "min_y": -30, "min_z": -30,
                               "size_x": 60, "size_y": 60, "size_z": 60})";
  const BopImport b = import_bop(one_object(ball, "[1,0,0, 0,1,0, 0,0,1]", "[0, 0, 1000]"), o);
  ASSERT_GE(b.warnings.size(), 1u);
  EXPECT_EQ(b.warnings[0],
            "models_info.json: 1: not box-like (diameter 60.0 mm, box diagonal 103.9 mm): its "
            "bounding box over-approximates it");
}

TEST(BopImport, ImageChoice) {
  BopFiles f = base_files();
  BopImportOptions o = with_size();
  o.image_id = "000003";  // BOP file names use 6 digits; the keys do not
  EXPECT_EQ(import_bop(f, o).image_id, "3");
  o.image_id = "7";
  EXPECT_EQ(error_of(f, o), "scene_gt.json: (root): no image \"7\" (the file has 1 image)");
  f.scene_gt.text = R"({"0": [], "1": []})";
  EXPECT_EQ(error_of(f), "scene_gt.json: (root): 2 images (0, 1): choose one with --image");
  o.image_id = "1";
  f.scene_camera.text = R"({"1": {"cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1]}})";
  f.scene_gt_info = {};
  EXPECT_EQ(error_of(f, o), "scene_gt.json: 1: no objects to import (0 instances, all left out)");
}

TEST(BopImport, ImageSizeIsNeededWithACamera) {
  EXPECT_EQ(error_of(base_files(), {}),
            "scene_camera.json: 3: the image size is not in the file (cam_K has none): give it "
            "(--image-size WIDTHxHEIGHT) or the dataset's camera.json (--camera)");
  BopFiles f = base_files();
  f.camera = {"camera.json", R"({"cx": 320, "cy": 240, "depth_scale": 1.0, "fx": 500,
      "fy": 500, "height": 480, "width": 640})"};
  EXPECT_EQ(import_bop(f, {}).scene.camera.height, 480);
  BopImportOptions o;
  o.min_visib_fract = 2;
  EXPECT_EQ(error_of(base_files(), o),
            "invalid option: min_visib_fract: expected a number in [0, 1]");
}

TEST(BopImport, OutputLoadsAndRoundTrips) {
  const Scene s = import_bop(base_files(), with_size()).scene;
  const Scene back = parse_scene(scene_to_json(s), "out.scene.json");
  ASSERT_EQ(back.objects.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    EXPECT_TRUE(back.objects[i].pose_table.isApprox(s.objects[i].pose_table, 1e-12));
  EXPECT_NE(back.provenance_json.find(R"("generator":"ksmc scene import-bop")"), std::string::npos);
}

// Real data: shuanglu2023 (scene_gt, scene_camera with cam_R_w2c, scene_gt_info) with a stand-in
// models_info (tests/data/bop/README.md); eleGo9 (scene_gt + models_info, no camera file).
TEST(BopImport, ShuangluSampleRestsOnWorldZZero) {
  BopFiles f;
  f.scene_gt = read_bop_file(kSamples + "shuanglu2023_ObjectDetection_scene_gt_first3.json");
  f.scene_camera =
      read_bop_file(kSamples + "shuanglu2023_ObjectDetection_scene_camera_first3.json");
  f.scene_gt_info =
      read_bop_file(kSamples + "shuanglu2023_ObjectDetection_scene_gt_info_first3.json");
  f.models_info = read_bop_file(kData + "shuanglu_standin_models_info.json");
  for (const char* image : {"0", "1", "2"}) {
    BopImportOptions o = with_size();
    o.image_id = image;
    const BopImport r = import_bop(f, o);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
    ASSERT_EQ(r.scene.objects.size(), 6u);
    const Scene back = parse_scene(scene_to_json(r.scene), "out.scene.json");
    const SceneEvidence ev = compute_evidence(back, {});
    for (std::size_t i = 1; i <= 6; ++i) {
      EXPECT_TRUE(ev.at(ev.contact, 0, i)) << image << " " << i;
      EXPECT_TRUE(ev.stable[i]) << image << " " << i;
    }
  }
}

TEST(BopImport, ShuangluSampleRunsThroughSceneAnalyze) {
  BopFiles f;
  f.scene_gt = read_bop_file(kSamples + "shuanglu2023_ObjectDetection_scene_gt_first3.json");
  f.scene_camera =
      read_bop_file(kSamples + "shuanglu2023_ObjectDetection_scene_camera_first3.json");
  f.models_info = read_bop_file(kData + "shuanglu_standin_models_info.json");
  BopImportOptions o = with_size();
  o.image_id = "1";
  Scene s = parse_scene(scene_to_json(import_bop(f, o).scene), "out.scene.json");
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto model =
      load_scene_rules(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln", s, sources, diags);
  ASSERT_TRUE(model.has_value()) << diags.render(sources);
  AnalyzeOptions ao;
  ao.ddmcmc.iterations = 30;
  const SceneAnalysis a = analyze_scene(s, *model, ao);
  // No keypoints: the pose prior alone; all six boxes stand on the table, none false or hidden.
  ASSERT_EQ(a.graph.nodes.size(), 7u);
  for (std::size_t b = 1; b < a.graph.nodes.size(); ++b) {
    EXPECT_TRUE(std::isfinite(a.graph.nodes[b].p_false)) << b;
    EXPECT_TRUE(std::isfinite(a.graph.nodes[b].p_hidden)) << b;
    EXPECT_LT(a.graph.nodes[b].p_false, 0.4) << b;
    EXPECT_LT(a.graph.nodes[b].p_hidden, 0.4) << b;
  }
}

TEST(BopImport, EleGo9SampleFromTheLowestObject) {
  BopFiles f;
  f.scene_gt = read_bop_file(kSamples + "eleGo9_6d-eval_scene_gt.json");
  f.models_info = read_bop_file(kSamples + "eleGo9_6d-eval_models_info.json");
  BopImportOptions o;
  o.image_id = "0";
  EXPECT_EQ(error_of(f, o),
            "scene_camera.json: 0: no cam_R_w2c/cam_t_w2c for the table frame: take it from the "
            "lowest object (--table-from-lowest) or give it (--table-transform)");
  o.table = BopTableSource::Lowest;
  const BopImport r = import_bop(f, o);
  EXPECT_FALSE(r.scene.has_camera);
  ASSERT_EQ(r.scene.objects.size(), 4u);
  const Scene back = parse_scene(scene_to_json(r.scene), "out.scene.json");
  const SceneEvidence ev = compute_evidence(back, {});
  std::size_t on_table = 0;
  for (std::size_t i = 1; i <= 4; ++i) on_table += ev.at(ev.contact, 0, i) ? 1 : 0;
  EXPECT_GE(on_table, 1u);
}

// One test per malformed variant: tests/data/bop/<variant>/ replaces files of the base set and
// holds the expected located error in `expected_error`.
std::vector<std::string> variants() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kData))
    // base: the well-formed scene; elego9 and results: the import-bop --results data.
    if (e.is_directory() && e.path().filename() != "base" && e.path().filename() != "elego9" &&
        e.path().filename() != "results")
      out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

class MalformedBop : public ::testing::TestWithParam<std::string> {};

TEST_P(MalformedBop, GivesItsLocatedError) {
  const std::string dir = kData + GetParam() + "/";
  BopFiles f = base_files();
  for (BopFile* file : {&f.scene_gt, &f.scene_camera, &f.models_info, &f.scene_gt_info})
    if (fs::exists(dir + file->name)) file->text = slurp(dir + file->name);
  std::string expected = slurp(dir + "expected_error");
  ASSERT_FALSE(expected.empty()) << "no expected_error in " << dir;
  if (expected.back() == '\n') expected.pop_back();
  EXPECT_EQ(error_of(f), expected);
}

INSTANTIATE_TEST_SUITE_P(Variants, MalformedBop, ::testing::ValuesIn(variants()),
                         [](const auto& info) { return info.param; });

TEST(MalformedBopVariants, AreThere) { EXPECT_GE(variants().size(), 20u); }

}  // namespace
}  // namespace ksmc::scene
