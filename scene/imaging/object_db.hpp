#pragma once
/// The object database (paper, "Object Database"; docs/scene-detect.md): each object is a box
/// (half extents, class) with a texture image on any subset of its six faces, and the SIFT
/// keypoints of those textures as 3D points in the box frame with their descriptors. The pose
/// estimator matches image keypoints to these descriptors; the renderer draws the textures.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace ksmc::scene {

/// On-disk format version (docs/scene-detect.md "Object database"); a file of another version
/// is refused with both versions named.
inline constexpr int kObjectDbVersion = 1;
inline constexpr const char* kObjectDbFormat = "ksmc-object-db";

struct DbObject {
  std::string name;  ///< unique in the database
  std::string cls;   ///< class written to scene files
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  std::array<cv::Mat, 6> textures;  ///< per face (box_faces.hpp), 8-bit BGR; empty: untextured
  /// Keypoints: box-frame points (N x 3, CV_32F), the face each lies on (N x 1, CV_32S) and the
  /// SIFT descriptors (N x 128, CV_32F).
  cv::Mat points, faces, descriptors;
  [[nodiscard]] int num_keypoints() const { return points.rows; }
  [[nodiscard]] Eigen::Vector3d point(int i) const {
    return {points.at<float>(i, 0), points.at<float>(i, 1), points.at<float>(i, 2)};
  }
};

struct ObjectDb {
  std::vector<DbObject> objects;
  /// The FLANN index over the objects' descriptors in order (DescriptorIndex::save), when the
  /// database was built with one (`scene model` to a `.ksdb` file); empty: built when needed.
  std::vector<unsigned char> saved_index;
  /// Index of the object named `name`, or -1.
  [[nodiscard]] int find(const std::string& name) const;
  [[nodiscard]] std::size_t num_keypoints() const;
};

struct ModelOptions {
  /// Keypoints kept per face and view (object_db.cpp kDbViews: five views of each face, as it
  /// is, smaller and oblique), the strongest (SIFT response) first (default 300).
  int max_keypoints_per_face = 300;
  /// SIFT's contrast threshold in the face views (the detector's default, not OpenCV's 0.04:
  /// the image's shaded faces show keypoints of lower contrast, which the database needs too).
  double sift_contrast = 0.02;
  /// Procedural textures' resolution, pixels per metre (default 1000: 1 px/mm, about twice
  /// what a 640 x 480 camera with f = 525 px sees from 1 m).
  double px_per_m = 1000.0;
  /// Keypoints of the face textures' five views (make_db_object); false: none (an object of
  /// rendered views only, add_rendered_view_keypoints in db_views.hpp).
  bool texture_views = true;
};

/// Builds one object: its textures' SIFT keypoints moved onto the faces. Throws ImagingError for
/// invalid half extents, or a face texture that is not an 8-bit BGR image.
[[nodiscard]] DbObject make_db_object(const std::string& name, const std::string& cls,
                                      const Eigen::Vector3d& half_extents,
                                      const std::array<cv::Mat, 6>& textures,
                                      const ModelOptions& options);

/// The six procedural face textures (texture.hpp) of an object, seeded by `seed` and the face.
[[nodiscard]] std::array<cv::Mat, 6> procedural_faces(const Eigen::Vector3d& half_extents,
                                                      std::uint64_t seed, double px_per_m);

/// Writes the database (OpenCV FileStorage; `.yml.gz`, `.yml`, `.json`) atomically. Throws
/// ImagingError.
void save_object_db(const ObjectDb& db, const std::string& path);
/// Reads and checks a database: format, version, every object's members and matrix shapes.
/// Throws ImagingError naming the file and the object.
/// Without `textures` the face images are skipped (the pose estimator needs only keypoints).
[[nodiscard]] ObjectDb load_object_db(const std::string& path, bool textures = true);

}  // namespace ksmc::scene
