// Candidate database matches beyond the ratio test and the stereo free-space check
// (docs/scene-detect.md "Pose estimation", steps 3 and 6).
#include <gtest/gtest.h>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {
namespace {

/// One object whose points lie 2 cm apart along x, except point 3, which is point 0 seen in
/// another view (2 mm from it).
ObjectDb line_db() {
  ObjectDb db;
  DbObject o;
  o.name = "line";
  o.half_extents = {0.1, 0.05, 0.05};
  o.points = cv::Mat(4, 3, CV_32F, cv::Scalar(0));
  for (int i = 0; i < 3; ++i) o.points.at<float>(i, 0) = 0.02F * static_cast<float>(i);
  o.points.at<float>(3, 0) = 0.002F;
  o.faces = cv::Mat(4, 1, CV_32S, cv::Scalar(0));
  o.descriptors = cv::Mat(4, 128, CV_32F, cv::Scalar(0));
  db.objects.push_back(o);
  return db;
}

TEST(DetectChecks, NearNeighboursTakeCloseFacePointsOnce) {
  const ObjectDb db = line_db();
  EXPECT_TRUE(same_db_point(db, 0, 0, 0, 3));
  EXPECT_FALSE(same_db_point(db, 0, 0, 0, 1));
  EXPECT_FALSE(same_db_point(db, -1, 0, -1, 0));
  // Left: point 0, point 3 (the same face point), point 1 (within 1.2 x the nearest distance:
  // squared 144), point 2 too far (squared 200). Right: point 2 nearest, point 1 again.
  const std::vector<DbNeighbour> left{{0, 0, 100}, {0, 3, 110}, {0, 1, 140}, {0, 2, 200}};
  const std::vector<DbNeighbour> right{{0, 2, 50}, {0, 1, 60}};
  auto got = near_neighbours(db, {&left, &right}, 4, 1.2);
  const std::vector<std::pair<int, int>> want{{0, 0}, {0, 1}, {0, 2}};
  EXPECT_EQ(got, want);
  // Only the first neighbour of each list.
  got = near_neighbours(db, {&left, &right}, 1, 1.2);
  EXPECT_EQ(got, (std::vector<std::pair<int, int>>{{0, 0}, {0, 2}}));
  // The left list alone, with a factor that reaches point 2.
  got = near_neighbours(db, {&left}, 4, 1.5);
  EXPECT_EQ(got, (std::vector<std::pair<int, int>>{{0, 0}, {0, 1}, {0, 2}}));
  EXPECT_TRUE(near_neighbours(db, {&left}, 0, 1.2).empty());
}

TEST(DetectChecks, SeeThroughCountsPointsBehindTheBoxFront) {
  Pose box = Pose::Identity();
  box.translation() = Eigen::Vector3d(0, 0, 1.0);
  const Eigen::Vector3d h(0.05, 0.05, 0.05);
  const Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 4; ++i) pts.emplace_back(-0.03 + 0.02 * i, 0.01, 0.951);  // on its front
  pts.emplace_back(0.0, 0.0, 1.3);                                              // behind it
  pts.emplace_back(0.01, -0.02, 1.2);                                           // behind it
  pts.emplace_back(0.0, 0.0, 0.5);  // in front of it: an occluder, its ray never enters
  pts.emplace_back(0.4, 0.0, 1.0);  // beside it
  pts.emplace_back(0.0, 0.3, 1.3);  // beside it
  int hits = 0;
  EXPECT_DOUBLE_EQ(see_through_points(box, h, eye, pts, 0.02, &hits), 2.0 / 6.0);
  EXPECT_EQ(hits, 6);
  // Moved 40 cm to the side, no ray enters it.
  box.translation().x() = 0.4;
  pts.pop_back();
  pts.pop_back();
  EXPECT_DOUBLE_EQ(see_through_points(box, h, eye, pts, 0.02, &hits), 0.0);
  EXPECT_EQ(hits, 0);
}

TEST(DetectChecks, OptionsNameTheFlag) {
  DetectOptions o;
  EXPECT_EQ(o.validate(), "");
  o.knn_candidates = 13;
  EXPECT_NE(o.validate().find("--knn-candidates"), std::string::npos);
  o = {};
  o.knn_factor = 0.9;
  EXPECT_NE(o.validate().find("--knn-factor"), std::string::npos);
  o = {};
  o.max_see_through_stereo = -0.1;
  EXPECT_NE(o.validate().find("--max-see-through-stereo"), std::string::npos);
}

}  // namespace
}  // namespace ksmc::scene
