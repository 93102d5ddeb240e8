#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/object_db.hpp"
#include "scene/imaging/texture.hpp"

namespace ksmc::scene {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("ksmc_imaging_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(BoxFaces, TexturePixelsLieOnTheirFace) {
  const Eigen::Vector3d h(0.05, 0.03, 0.1);
  for (int f = 0; f < kBoxFaces; ++f) {
    const FaceFrame frame = box_face(h, f);
    EXPECT_EQ(box_face_index(box_face_name(f)), f);
    // Seen from outside, columns x rows points along the outward normal (unmirrored).
    EXPECT_NEAR(frame.u_dir.cross(frame.v_dir).dot(frame.normal), -1.0, 1e-12);
    const Eigen::Vector3d corner = face_point(frame, -0.5, -0.5, 100, 60);
    const int a = f / 2;
    EXPECT_NEAR(std::abs(corner[a]), h[a], 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(corner[k]), h[k], 1e-12) << f << " " << k;
  }
}

TEST(Texture, ProceduralIsDeterministicAndRich) {
  const cv::Mat a = procedural_texture(7, 200, 120), b = procedural_texture(7, 200, 120);
  const cv::Mat c = procedural_texture(8, 200, 120);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(ObjectDb, KeypointsAreOnTheBoxSurface) {
  const Eigen::Vector3d h(0.05, 0.04, 0.06);
  const DbObject o = make_db_object("a", "box", h, procedural_faces(h, 3, 1000), {});
  ASSERT_GT(o.num_keypoints(), 200);
  EXPECT_EQ(o.descriptors.rows, o.num_keypoints());
  for (int i = 0; i < o.num_keypoints(); ++i) {
    const Eigen::Vector3d p = o.point(i);
    const int a = o.faces.at<int>(i) / 2;
    EXPECT_NEAR(std::abs(p[a]), h[a], 1e-6);
    EXPECT_LE((p.cwiseAbs() - h).maxCoeff(), 1e-3);  // inside the face (1 mm)
  }
}

TEST(ObjectDb, SavesAndLoadsTheSameDatabase) {
  const Eigen::Vector3d h(0.03, 0.03, 0.04);
  std::array<cv::Mat, 6> faces;
  faces[0] = procedural_texture(1, 60, 80);  // one face only
  ObjectDb db;
  db.objects.push_back(make_db_object("one", "cup", h, faces, {}));
  const fs::path path = temp_dir("roundtrip") / "db.yml.gz";
  save_object_db(db, path.string());
  const ObjectDb back = load_object_db(path.string());
  ASSERT_EQ(back.objects.size(), 1u);
  const DbObject& o = back.objects[0];
  EXPECT_EQ(o.name, "one");
  EXPECT_EQ(o.cls, "cup");
  EXPECT_EQ(o.half_extents, h);
  EXPECT_EQ(cv::norm(o.points, db.objects[0].points, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(o.descriptors, db.objects[0].descriptors, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(o.textures[0], faces[0], cv::NORM_INF), 0.0);
  for (int f = 1; f < kBoxFaces; ++f) EXPECT_TRUE(o.textures[f].empty());
  EXPECT_TRUE(load_object_db(path.string(), false).objects[0].textures[0].empty());
}

TEST(ObjectDb, RefusesAnotherFormatVersion) {
  const fs::path path = temp_dir("version") / "db.yml";
  std::ofstream(path) << "%YAML:1.0\n---\nformat: \"ksmc-object-db\"\nversion: 99\nobjects: []\n";
  try {
    (void)load_object_db(path.string());
    FAIL() << "no error";
  } catch (const ImagingError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99 is not supported"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "%YAML:1.0\n---\nformat: \"other\"\n";
  EXPECT_THROW((void)load_object_db(path.string()), ImagingError);
  EXPECT_THROW((void)load_object_db((path.parent_path() / "missing.yml").string()), ImagingError);
}

TEST(ImageIo, DepthPngRoundTrip) {
  cv::Mat d(5, 7, CV_16UC1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      d.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(x * 9000 + y);
  const auto png = encode_depth_png(d);
  const fs::path path = temp_dir("depth") / "d.png";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const cv::Mat back = read_depth_image(path.string());
  EXPECT_EQ(cv::norm(back, d, cv::NORM_INF), 0.0);
  EXPECT_THROW((void)read_colour_image((path.parent_path() / "none.png").string()), ImagingError);
}

}  // namespace
}  // namespace ksmc::scene
