// BOP results CSV import (scene/datasets/bop_import_results.hpp): rows, merging into hypotheses,
// ground-truth labels; the eleGo9 sample round-tripped from a CSV made from its ground truth.
#include "scene/datasets/bop_import_results.hpp"

#include <gtest/gtest.h>

#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

const std::string kData = std::string(KSMC_SOURCE_DIR) + "/tests/data/bop";

std::string error_of(const std::string& csv) {
  try {
    (void)read_bop_results({"r.csv", csv});
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

BopFiles base_files(bool gt) {
  BopFiles f;
  f.models_info = read_bop_file(kData + "/base/models_info.json");
  f.scene_camera = read_bop_file(kData + "/base/scene_camera.json");
  if (gt) f.scene_gt = read_bop_file(kData + "/base/scene_gt.json");
  return f;
}

TEST(BopResults, ReadsRowsWithLocatedErrors) {
  const auto rows = read_bop_results(read_bop_file(kData + "/results/base_results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].line, 3u);
  EXPECT_EQ(rows[1].obj_id, 2);
  EXPECT_DOUBLE_EQ(rows[1].score, 0.4);
  EXPECT_DOUBLE_EQ(rows[1].t_m2c_mm.x(), 1.5);
  // 0.99999 is snapped to a rotation.
  EXPECT_LT((rows[1].R_m2c.transpose() * rows[1].R_m2c - Eigen::Matrix3d::Identity()).norm(),
            1e-12);
  const std::string h = "scene_id,im_id,obj_id,score,R,t,time\n";
  EXPECT_EQ(error_of(h + "1,3,2,0.9,1 0 0 0 1 0 0 0,0 0 900,1\n"),
            "r.csv:2: R: expected 9 numbers separated by spaces, got 8");
  EXPECT_EQ(error_of(h + "\n1,3,2,0.9,1 0 0 0 1 0 0 0 1,0 0 900\n"),
            "r.csv:3: expected 7 comma-separated fields (scene_id,im_id,obj_id,score,R,t,time), "
            "got 6");
  EXPECT_EQ(error_of(h + "1,3,2,1.9,1 0 0 0 1 0 0 0 1,0 0 900,1\n"),
            "r.csv:2: score: 1.9 is outside [0, 1] (the scene format's confidence); scale the "
            "estimator's scores first");
  EXPECT_EQ(error_of(h + "1,x,2,0.9,1 0 0 0 1 0 0 0 1,0 0 900,1\n"),
            "r.csv:2: im_id: expected a non-negative integer, got 'x'");
  EXPECT_NE(
      error_of(h + "1,3,2,0.9,2 0 0 0 1 0 0 0 1,0 0 900,1\n").find("r.csv:2: R: not a rotation"),
      std::string::npos);
  EXPECT_EQ(error_of("scene_id,im_id\n"),
            "r.csv:1: expected the BOP header 'scene_id,im_id,obj_id,score,R,t,time', got "
            "'scene_id,im_id'");
}

TEST(BopResults, MergesDuplicatesAndLabelsTheGroundTruth) {
  const auto rows = read_bop_results(read_bop_file(kData + "/results/base_results.csv"));
  BopResultsOptions o;
  o.import.image_id = "3";
  o.import.width = 640;
  o.import.height = 480;
  const BopImport r = import_bop_results(base_files(true), "r.csv", rows, o);
  const Scene& s = r.scene;
  ASSERT_EQ(s.objects.size(), 2u);
  // Ordered by score: the box on the cube (0.9) with its near duplicate (0.4), then the invented
  // cube (0.7).
  EXPECT_EQ(s.objects[0].cls, "obj_000002");
  EXPECT_DOUBLE_EQ(*s.objects[0].score, 0.9);
  ASSERT_EQ(s.objects[0].hypotheses.size(), 1u);
  EXPECT_DOUBLE_EQ(*s.objects[0].hypotheses[0].score, 0.4);
  EXPECT_EQ(s.objects[1].cls, "obj_000001");
  EXPECT_TRUE(s.objects[1].hypotheses.empty());
  ASSERT_TRUE(s.ground_truth.has_value());
  // The invented cube matches no instance: false. The real cube was not found and supports the
  // box: the box is hidden. No support edge is between found instances.
  EXPECT_EQ(s.ground_truth->false_ids, std::vector<std::string>{"2"});
  EXPECT_EQ(s.ground_truth->hidden_ids, std::vector<std::string>{"1"});
  EXPECT_TRUE(s.ground_truth->support.empty());
  EXPECT_TRUE(s.ground_truth->support_labelled);
  // What is written loads again, as version 2.
  const Scene back = parse_scene(scene_to_json(s), "back.json");
  EXPECT_EQ(back.version, 2);
  EXPECT_EQ(back.objects[0].hypotheses.size(), 1u);
  // Without the ground truth: no labels.
  EXPECT_FALSE(import_bop_results(base_files(false), "r.csv", rows, o).scene.ground_truth);
}

TEST(BopResults, EleGo9RoundTrip) {
  const auto rows = read_bop_results(read_bop_file(kData + "/results/elego9_results.csv"));
  BopFiles f;
  f.models_info = read_bop_file(kData + "/elego9/models_info.json");
  f.scene_gt = read_bop_file(kData + "/elego9/scene_gt.json");
  int images = 0;
  for (long long im = 0; im <= 10; ++im) {
    std::vector<BopEstimate> mine;
    for (const auto& r : rows)
      if (r.im_id == im) mine.push_back(r);
    ASSERT_FALSE(mine.empty());
    BopResultsOptions o;
    o.import.image_id = std::to_string(im);
    o.import.table = BopTableSource::Lowest;
    const BopImport r = import_bop_results(f, "r.csv", mine, o);
    const std::size_t instances = (mine.size() - 1) / 2;
    // One object per instance with its perturbed copy as a hypothesis, plus the invented one.
    ASSERT_EQ(r.scene.objects.size(), instances + 1) << "image " << im;
    for (std::size_t k = 0; k < instances; ++k)
      EXPECT_EQ(r.scene.objects[k].hypotheses.size(), 1u) << "image " << im;
    EXPECT_EQ(r.scene.ground_truth->false_ids,
              std::vector<std::string>{std::to_string(instances + 1)})
        << "image " << im;
    EXPECT_TRUE(r.scene.ground_truth->hidden_ids.empty()) << "image " << im;
    ++images;
  }
  EXPECT_EQ(images, 11);
}

}  // namespace
}  // namespace ksmc::scene
