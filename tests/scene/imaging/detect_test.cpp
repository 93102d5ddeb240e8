#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <nlohmann/json.hpp>
#include <numbers>

#include "scene/imaging/detect.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/render.hpp"
#include "test_scene.hpp"

namespace ksmc::scene {
namespace {

DetectInput input_of(const Scene& s, const Rendering& r) {
  DetectInput in;
  in.rig = s;
  in.rig.objects.clear();
  for (const auto& v : r.views) in.colour.push_back(v.colour);
  if (s.depth) in.depth = r.views[0].depth;
  return in;
}

double angle_deg(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / std::numbers::pi;
}

void expect_found(bool rgbd) {
  const Scene s = testing::imaging_scene(rgbd);
  const ObjectDb db = testing::procedural_db(s, 20);
  const Rendering r = render_scene(s, db, {});
  const DetectInput in = input_of(s, r);
  const Detection det = detect_objects(in, db, {});
  ASSERT_TRUE(det.has_table);
  const Scene out = detection_scene(det, in, db, {"a.png", "b.png"});
  ASSERT_EQ(out.objects.size(), 2u);
  for (const auto& o : out.objects) {
    const int t = db.find(nlohmann::json::parse(o.extra_json).at("db_object").get<std::string>());
    ASSERT_GE(t, 0);
    const Pose truth = s.table.T_sensor_table * s.objects[static_cast<std::size_t>(t)].pose_table;
    const Pose found = out.table.T_sensor_table * o.pose_table;
    EXPECT_LT((truth.translation() - found.translation()).norm(), 0.005) << o.id;
    EXPECT_LT(angle_deg(truth, found), 2.0) << o.id;
    EXPECT_GE(o.keypoints.model.size(), 6u);
    EXPECT_EQ(o.keypoints.depth_m.empty(), !rgbd);
    if (!rgbd) {
      ASSERT_EQ(o.keypoints.other_views.size(), 1u);
    }
    // The table plane: the object stands on it (its bottom within 5 mm of z = 0).
    const Eigen::Vector3d bottom = o.pose_table * Eigen::Vector3d(0, 0, -o.half_extents.z());
    EXPECT_NEAR(bottom.z(), 0.0, 0.005) << o.id;
  }
  EXPECT_EQ(out.camera.image, "a.png");
}

TEST(Detect, StereoFindsBothBoxes) { expect_found(false); }
TEST(Detect, RgbdFindsBothBoxes) { expect_found(true); }

/// A box of 8 x 6 x 4 cm whose database holds `n` points on its +z face, descriptor i all
/// `i + 1` (distinct, far apart).
DbObject grid_object(int n) {
  DbObject o;
  o.name = "grid";
  o.half_extents = {0.04, 0.03, 0.02};
  o.points = cv::Mat(n, 3, CV_32F);
  o.faces = cv::Mat(n, 1, CV_32S, cv::Scalar(4));
  o.descriptors = cv::Mat(n, 128, CV_32F);
  for (int i = 0; i < n; ++i) {
    o.points.at<float>(i, 0) = static_cast<float>(-0.035 + 0.07 * (i % 5) / 4.0);
    o.points.at<float>(i, 1) = static_cast<float>(-0.025 + 0.05 * (i / 5) / 3.0);
    o.points.at<float>(i, 2) = 0.02F;
    o.descriptors.row(i).setTo(static_cast<float>(i + 1));
  }
  return o;
}

Pose test_pose() {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.05, -0.02, 0.8);
  return p;
}

TEST(Detect, TriplesFindAPoseAmongManyWrongMatches) {
  const DbObject o = grid_object(20);
  const Pose truth = test_pose();
  std::vector<Correspondence> all;
  cv::RNG rng(3);
  for (int i = 0; i < 8; ++i) all.push_back({0, i, truth * o.point(i), i, i, 0.0});
  for (int i = 0; i < 80; ++i)  // wrong matches spread over half a metre
    all.push_back({0, rng.uniform(0, 20),
                   Eigen::Vector3d(rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25),
                                   0.8 + rng.uniform(-0.2, 0.2)),
                   100 + i, 100 + i, 0.0});
  std::vector<int> corr(all.size());
  for (std::size_t i = 0; i < corr.size(); ++i) corr[i] = static_cast<int>(i);
  DetectOptions opt;
  opt.min_inliers = 6;
  const auto clusters = pose_clusters(all, corr, o, opt, 7);
  ASSERT_FALSE(clusters.empty());
  EXPECT_GE(clusters.front().inliers.size(), 8u);
  EXPECT_LT((clusters.front().sensor_from_object.translation() - truth.translation()).norm(), 1e-3);
}

TEST(Detect, GuidedMatchingTakesPointsOnTheBoxWithAgreeingDescriptors) {
  const DbObject o = grid_object(20);
  const Pose truth = test_pose();
  cv::Mat left(6, 128, CV_32F);
  std::vector<Point3dCandidate> cand;
  auto add = [&](int row, const Eigen::Vector3d& p, float desc, float nearest_sq) {
    left.row(row).setTo(desc);
    cand.push_back({p, row, -1, 0.0, nearest_sq});
  };
  // Rows 0-2: on database points 3, 4, 5 with their descriptors (their global nearest neighbour
  // as close): matched. Row 3: point 6's place, descriptor far from it: not matched. Row 4:
  // point 7's place but 3 cm above the face: not on the box. Row 5: descriptor close to point 8
  // but a much closer one elsewhere in the database: not matched.
  for (int i = 0; i < 3; ++i) add(i, truth * o.point(3 + i), static_cast<float>(4 + i), 0.0F);
  add(3, truth * o.point(6), 50.0F, 1.0F);
  add(4, truth * (o.point(7) + Eigen::Vector3d(0, 0, 0.03)), 8.0F, 0.0F);
  add(5, truth * o.point(8), 9.5F, 1.0F);
  std::vector<Correspondence> all;
  DetectOptions opt;
  int surface = 0;
  const auto idx = guided_matches(truth, o, 0, cand, left, cv::Mat(), 0.006, opt, all, &surface);
  ASSERT_EQ(idx.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(all[static_cast<std::size_t>(idx[static_cast<std::size_t>(i)])].db_point, 3 + i);
    EXPECT_TRUE(all[static_cast<std::size_t>(idx[static_cast<std::size_t>(i)])].guided);
  }
  EXPECT_EQ(surface, 5);
}

TEST(Detect, RigidFitRecoversATransform) {
  Pose t = Pose::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.1, -0.2, 0.9);
  Eigen::Matrix3Xd m(3, 4);
  m << 0, 0.1, 0, 0.05, 0, 0, 0.1, 0.02, 0, 0, 0, 0.07;
  const Eigen::Matrix3Xd s = t * m;
  EXPECT_LT((rigid_fit(m, s).matrix() - t.matrix()).norm(), 1e-9);
}

TEST(Detect, TablePlaneIgnoresOutliers) {
  std::vector<Eigen::Vector3d> pts;
  Pose plane = Pose::Identity();
  plane.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  plane.translation() = Eigen::Vector3d(0, 0.2, 0.8);
  for (int i = 0; i < 100; ++i)
    pts.push_back(plane * Eigen::Vector3d(0.01 * (i % 10) - 0.05, 0.01 * (i / 10) - 0.05, 0));
  for (int i = 0; i < 30; ++i) pts.push_back(Eigen::Vector3d(0.01 * i, -0.1, 0.5 + 0.01 * i));
  const PlaneFit fit = fit_table_plane(pts, {});
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.inliers, 100);
  const Eigen::Vector3d n = fit.T_sensor_table.linear().col(2);
  EXPECT_NEAR(std::abs(n.dot(plane.linear().col(2))), 1.0, 1e-9);
  EXPECT_LT(n.dot(fit.T_sensor_table.translation()), 0.0);  // the normal faces the camera
  EXPECT_FALSE(fit_table_plane({pts.begin(), pts.begin() + 5}, {}).found);
}

TEST(Detect, ChecksImagesAgainstTheCalibration) {
  const Scene s = testing::imaging_scene(false);
  DetectInput in;
  in.rig = s;
  in.colour = {cv::Mat(480, 640, CV_8UC3), cv::Mat(240, 320, CV_8UC3)};
  EXPECT_NE(check_detect_input(in).find("image 2 is 320 x 240 pixels but camera 'right'"),
            std::string::npos)
      << check_detect_input(in);
  in.colour.pop_back();
  EXPECT_NE(check_detect_input(in).find("expected 2 colour image(s), got 1"), std::string::npos);
  in.rig.other_cameras.clear();
  EXPECT_NE(check_detect_input(in).find("not supported yet"), std::string::npos);
  DetectInput rgbd;
  rgbd.rig = testing::imaging_scene(true);
  rgbd.colour = {cv::Mat(480, 640, CV_8UC3)};
  EXPECT_NE(check_detect_input(rgbd).find("needs a depth image"), std::string::npos);
  ObjectDb empty;
  in.colour.push_back(cv::Mat(480, 640, CV_8UC3));
  in.rig = s;
  EXPECT_THROW((void)detect_objects(in, empty, {}), ImagingError);
}

TEST(Detect, BlankImagesFindNothingAndSaySo) {
  const Scene s = testing::imaging_scene(false);
  const ObjectDb db = testing::procedural_db(s, 20);
  DetectInput in;
  in.rig = s;
  in.colour = {cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)),
               cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90))};
  const Detection det = detect_objects(in, db, {});
  EXPECT_TRUE(det.objects.empty());
  EXPECT_FALSE(det.has_table);
  ASSERT_FALSE(det.warnings.empty());
  EXPECT_EQ(det.warnings[0], "image 1 has no SIFT keypoints");
}

}  // namespace
}  // namespace ksmc::scene
