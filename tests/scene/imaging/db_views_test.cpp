// The database of rendered views (db_views.hpp), its binary form (.ksdb) and the saved descriptor
// index (descriptor_index.hpp).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "scene/imaging/db_views.hpp"
#include "scene/imaging/descriptor_index.hpp"
#include "scene/imaging/detect.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/render.hpp"
#include "test_scene.hpp"

namespace ksmc::scene {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("ksmc_dbviews_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A few views only, so that the tests stay fast.
DbViewOptions few_views() {
  DbViewOptions v;
  v.azimuths = 4;
  v.elevations_deg = {40};
  v.distances_m = {0.8};
  return v;
}

DbObject textured_box(const Eigen::Vector3d& h, std::uint64_t seed, bool texture_views) {
  ModelOptions m;
  m.texture_views = texture_views;
  return make_db_object("box", "box", h, procedural_faces(h, seed, 1000), m);
}

TEST(DbViews, RenderedKeypointsLieOnTheBoxAndCoverItsFaces) {
  const Eigen::Vector3d h(0.05, 0.04, 0.07);
  DbObject o = textured_box(h, 3, /*texture_views=*/false);
  ASSERT_EQ(o.num_keypoints(), 0);
  add_rendered_view_keypoints(o, {}, few_views());
  ASSERT_GT(o.num_keypoints(), 300);
  ASSERT_EQ(o.descriptors.rows, o.num_keypoints());
  ASSERT_EQ(o.faces.rows, o.num_keypoints());
  std::array<int, 6> per_face{};
  for (int i = 0; i < o.num_keypoints(); ++i) {
    const Eigen::Vector3d p = o.point(i);
    const int f = o.faces.at<int>(i);
    ASSERT_GE(f, 0);
    ASSERT_LT(f, 6);
    ++per_face[static_cast<std::size_t>(f)];
    // On the face it names: its coordinate along the face's axis is the half extent.
    EXPECT_NEAR(p[f / 2], (f % 2 == 0 ? 1 : -1) * h[f / 2], 1e-5) << i;
    EXPECT_LE((p.cwiseAbs() - h).maxCoeff(), 1e-5) << i;
  }
  // Standing on each axis in turn, every face is seen from the side or from above.
  for (int f = 0; f < 6; ++f) EXPECT_GT(per_face[static_cast<std::size_t>(f)], 10) << f;
}

TEST(DbViews, KeepsTheStrongestPerViewAndSkipsUntexturedFaces) {
  const Eigen::Vector3d h(0.05, 0.04, 0.07);
  DbObject o = textured_box(h, 3, false);
  for (int f = 1; f < 6; ++f) o.textures[f] = cv::Mat();  // +x only
  ModelOptions capped;
  capped.max_keypoints_per_face = 5;
  add_rendered_view_keypoints(o, capped, few_views());
  ASSERT_GT(o.num_keypoints(), 0);
  EXPECT_LE(o.num_keypoints(), 5 * 12);  // 12 views, 5 each at most
  for (int i = 0; i < o.num_keypoints(); ++i) EXPECT_EQ(o.faces.at<int>(i), 0);
  DbObject plain;
  plain.name = "plain";
  plain.half_extents = h;
  add_rendered_view_keypoints(plain, {}, few_views());
  EXPECT_EQ(plain.num_keypoints(), 0);
}

TEST(DbViews, RenderedViewsAreDeterministic) {
  const Eigen::Vector3d h(0.04, 0.04, 0.05);
  DbObject a = textured_box(h, 9, false), b = textured_box(h, 9, false);
  add_rendered_view_keypoints(a, {}, few_views());
  add_rendered_view_keypoints(b, {}, few_views());
  ASSERT_EQ(a.num_keypoints(), b.num_keypoints());
  EXPECT_EQ(cv::norm(a.points, b.points, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
}

ObjectDb two_object_db() {
  ObjectDb db;
  db.objects.push_back(textured_box({0.05, 0.04, 0.07}, 3, true));
  db.objects.push_back(textured_box({0.03, 0.03, 0.03}, 4, true));
  db.objects[1].name = "small";
  db.objects[1].textures[5] = cv::Mat();  // one face untextured
  return db;
}

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(b.data(), static_cast<std::streamsize>(b.size()));
}

TEST(ObjectDbBinary, SavesAndLoadsTheSameDatabaseWithItsIndex) {
  ObjectDb db = two_object_db();
  add_saved_index(db, 4, 1);
  ASSERT_FALSE(db.saved_index.empty());
  const fs::path path = temp_dir("roundtrip") / "db.ksdb";
  save_object_db(db, path.string());
  const ObjectDb back = load_object_db(path.string());
  ASSERT_EQ(back.objects.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const DbObject &a = db.objects[i], &b = back.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.cls, b.cls);
    EXPECT_EQ(a.half_extents, b.half_extents);
    EXPECT_EQ(cv::norm(a.points, b.points, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.faces, b.faces, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
    for (int f = 0; f < 6; ++f) {
      ASSERT_EQ(a.textures[f].empty(), b.textures[f].empty());
      if (!a.textures[f].empty())
        EXPECT_EQ(cv::norm(a.textures[f], b.textures[f], cv::NORM_INF), 0.0);
    }
  }
  EXPECT_EQ(back.saved_index, db.saved_index);
  EXPECT_TRUE(load_object_db(path.string(), false).objects[0].textures[0].empty());
}

TEST(ObjectDbBinary, RefusesTruncatedDamagedAndOtherVersions) {
  ObjectDb db = two_object_db();
  const fs::path dir = temp_dir("bad");
  const fs::path good = dir / "db.ksdb";
  save_object_db(db, good.string());
  const std::vector<char> bytes = bytes_of(good);
  auto message = [](const fs::path& p) {
    try {
      (void)load_object_db(p.string());
    } catch (const ImagingError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const fs::path bad = dir / "bad.ksdb";
  // Cut in the middle of the first object's descriptors.
  write_bytes(
      bad, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 3)));
  EXPECT_NE(message(bad).find("truncated"), std::string::npos) << message(bad);
  EXPECT_NE(message(bad).find("objects[0]"), std::string::npos) << message(bad);
  // Another version (the 4 bytes after the magic).
  std::vector<char> v = bytes;
  v[8] = 7;
  write_bytes(bad, v);
  EXPECT_NE(message(bad).find("version 7 is not supported"), std::string::npos) << message(bad);
  // Bytes after the end.
  v = bytes;
  v.push_back('x');
  write_bytes(bad, v);
  EXPECT_NE(message(bad).find("does not end"), std::string::npos) << message(bad);
}

TEST(DescriptorIndex, ASavedIndexFindsWhatTheBuiltOneFinds) {
  ObjectDb db = two_object_db();
  add_saved_index(db, 4, 1);
  const cv::Mat all = database_descriptors(db);
  const DescriptorIndex built(all, 4, 1);
  const auto loaded = DescriptorIndex::load(all, db.saved_index);
  ASSERT_NE(loaded, nullptr);
  EXPECT_EQ(loaded->trees(), 4);
  // Queries: the descriptors disturbed a little.
  cv::Mat q = all.rowRange(0, 200).clone();
  cv::Mat noise(q.size(), CV_32F);
  cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0, 8);
  q += noise;
  cv::Mat i1, d1, i2, d2;
  built.knn_search(q, 5, 32, i1, d1);
  loaded->knn_search(q, 5, 32, i2, d2);
  EXPECT_EQ(cv::norm(i1, i2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(d1, d2, cv::NORM_INF), 0.0);
  // Most find the descriptor they came from first.
  int self = 0;
  for (int r = 0; r < q.rows; ++r) self += i2.at<int>(r, 0) == r ? 1 : 0;
  EXPECT_GT(self, 150);
}

TEST(DescriptorIndex, TheSameDescriptorsAndSeedSaveTheSameBytes) {
  ObjectDb db = two_object_db();
  const cv::Mat all = database_descriptors(db);
  const auto first = std::make_unique<DescriptorIndex>(all, 4, 1);
  const auto second = std::make_unique<DescriptorIndex>(all, 4, 1);  // other node addresses
  EXPECT_EQ(first->save(), second->save());
  EXPECT_NE(first->save(), DescriptorIndex(all, 4, 2).save());
}

TEST(DescriptorIndex, ASavedIndexOfOtherDescriptorsOrDamagedIsNotUsed) {
  ObjectDb db = two_object_db();
  add_saved_index(db, 4, 1);
  const cv::Mat all = database_descriptors(db);
  EXPECT_EQ(DescriptorIndex::load(all.rowRange(0, all.rows - 1), db.saved_index), nullptr);
  std::vector<unsigned char> damaged = db.saved_index;
  damaged[damaged.size() / 2] ^= 0x40;
  EXPECT_EQ(DescriptorIndex::load(all, damaged), nullptr);
  EXPECT_EQ(DescriptorIndex::load(all, {}), nullptr);
  // A split dimension out of range with a checksum that fits (a crafted file): the trees are
  // walked before FLANN gets them. The header is 48 bytes, its checksum (FNV-1a of the trees) the
  // last 8; the trees start with their count (int), then the first root node's split dimension.
  std::vector<unsigned char> crafted = db.saved_index;
  const int dim = 1000;
  std::memcpy(crafted.data() + 48 + sizeof(int), &dim, sizeof dim);
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 48; i < crafted.size(); ++i) h = (h ^ crafted[i]) * 1099511628211ULL;
  std::memcpy(crafted.data() + 40, &h, sizeof h);
  EXPECT_EQ(DescriptorIndex::load(all, crafted), nullptr);
  // The same bytes with the original dimension load again (so the header layout above is right).
  std::memcpy(crafted.data() + 48 + sizeof(int), db.saved_index.data() + 48 + sizeof(int),
              sizeof dim);
  h = 1469598103934665603ULL;
  for (std::size_t i = 48; i < crafted.size(); ++i) h = (h ^ crafted[i]) * 1099511628211ULL;
  std::memcpy(crafted.data() + 40, &h, sizeof h);
  EXPECT_NE(DescriptorIndex::load(all, crafted), nullptr);
  // The same number of rows, other descriptors: the rows do not find themselves.
  cv::Mat other = all.clone();
  cv::flip(other, other, 0);
  other.row(0) += 3;
  EXPECT_EQ(DescriptorIndex::load(other, db.saved_index), nullptr);
}

TEST(DbViews, DetectionWithARenderedViewDatabaseFindsBothBoxes) {
  const Scene s = testing::imaging_scene(false);
  ObjectDb db = testing::procedural_db(s, 20);
  DbViewOptions v;
  v.azimuths = 6;
  v.elevations_deg = {30, 60};
  v.distances_m = {0.8};
  for (auto& o : db.objects) add_rendered_view_keypoints(o, {}, v);
  add_saved_index(db, DetectOptions{}.index_trees, 1);
  const Rendering r = render_scene(s, db, {});
  DetectInput in;
  in.rig = s;
  in.rig.objects.clear();
  for (const auto& view : r.views) in.colour.push_back(view.colour);
  const Detection det = detect_objects(in, db, {});
  ASSERT_EQ(det.objects.size(), 2u);
  for (const auto& o : det.objects) {
    const Pose truth =
        s.table.T_sensor_table * s.objects[static_cast<std::size_t>(o.db_object)].pose_table;
    EXPECT_LT((truth.translation() - o.hypotheses.front().sensor_from_object.translation()).norm(),
              0.01);
  }
}

}  // namespace
}  // namespace ksmc::scene
