#pragma once
/// The paper's pose estimation (Algorithm 1; docs/scene-detect.md "Pose estimation") from a
/// stereo pair or an RGB-D image: SIFT keypoints (OpenCV), checked by stereo matching (a left
/// keypoint and a right keypoint that are each other's best match among the keypoints near the
/// epipolar line, with Lowe's ratio test), matched to the object database (FLANN, ratio test);
/// a stereo keypoint is kept when its left and right keypoints match the same database point
/// (their nearest neighbours are the same face point, the database holding each from several
/// views, object_db.hpp; and at least one of them passes the ratio test),
/// and becomes a 3D point by triangulation (RGB-D: back-projection with the measured depth).
/// For each database object, pose hypotheses from random triples of its matches (Umeyama's
/// least-squares rigid fit, Eigen), clustered by pose; each cluster is refined on its inliers
/// (RANSAC-style: fit, re-select inliers, fit again). Clusters at one place are the hypotheses
/// of one object, best first; clusters elsewhere are other objects (a texture seen twice gives
/// two objects). The table is the dominant plane of the remaining 3D points (RANSAC).

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <utility>
#include <vector>

#include "scene/imaging/object_db.hpp"
#include "scene/imaging/verify.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

struct DetectOptions {
  std::uint64_t seed = 1;  ///< triple draws, table RANSAC, FLANN trees (unless saved in the DB)
  double db_ratio = 0.85;  ///< Lowe's ratio for database matches
  int index_trees = 4;     ///< KD-trees of the FLANN index over the database's descriptors
  int index_checks = 32;   ///< leaves FLANN visits per query
  /// SIFT's contrast threshold in the images (OpenCV's default 0.04; the faces are shaded, so
  /// lower finds keypoints on the darker ones).
  double sift_contrast = 0.02;
  double stereo_ratio = 0.9;  ///< Lowe's ratio for stereo matches
  double epipolar_px = 2.0;   ///< stereo candidates lie this close to the epipolar line
  int iterations = 300;       ///< triples drawn per database object
  double inlier_m = 0.01;     ///< a match agrees with a pose within this distance
  int min_inliers = 10;       ///< a hypothesis needs this many inliers after guided matching
  /// A detection with fewer than 2 x min_inliers inliers needs at least this score (the
  /// fraction of the 3D points on its box's surface that match it).
  double min_score = 0.35;
  /// RGB-D: a hypothesis is dropped when the depth image sees more than 2 cm behind more than
  /// this fraction of the points of its box's faces that face the camera (free space).
  double max_see_through = 0.25;
  /// Stereo: a hypothesis is dropped when more than this fraction of the stereo points whose
  /// left viewing ray enters its box lie more than 2 cm behind the box's front (free space;
  /// at least 4 such rays; 1: off).
  double max_see_through_stereo = 0.25;
  /// Drop hypotheses whose box centre is below a first fit of the table plane (every 3D point).
  bool table_check = true;
  /// A cluster needs this many to be tried by guided matching (3, the triple itself, since
  /// session 11: with hypothesis verification; 4 before).
  int seed_inliers = 3;
  /// Besides the ratio-test matches, a 3D point is a candidate match of every face point among
  /// the first `knn_candidates` database neighbours of its left or its right keypoint (RGB-D: its
  /// keypoint), at most `knn_factor` times that keypoint's nearest one's descriptor distance
  /// (0: ratio-test matches only, the default: with 3 the recall rose 1-4 points but the wrong
  /// detections and the end-to-end mistakes rose too; docs/scene-detect.md "Results").
  int knn_candidates = 0;
  double knn_factor = 1.2;
  /// Guided matching: a 3D point that a pose puts on a database point of the object matches it
  /// when their descriptor distance is at most this factor times the point's distance to its
  /// nearest neighbour in the whole database.
  double guided_factor = 1.3;
  double cluster_m = 0.02;  ///< hypotheses closer than this (and cluster_deg) cluster
  double cluster_deg = 10.0;
  int max_hypotheses = 4;         ///< per object, best first
  double depth_scale = 0.001;     ///< metres per unit of the depth image (RGB-D)
  double table_inlier_m = 0.006;  ///< table plane RANSAC tolerance
  int table_min_points = 12;      ///< fewer 3D points off the objects: no table plane
  /// Hypothesis verification (verify.hpp; docs/scene-detect.md "Hypothesis verification"): a
  /// hypothesis that keypoints alone do not accept (fewer than min_inliers guided inliers but at
  /// least verify_min_inliers, or failing min_score, or with fewer than min_inliers inliers of
  /// its own) is accepted when the image confirms it: the similarity (zero-mean NCC of its
  /// visible faces' textures with the image, both views for stereo) is at least
  /// verify_min_similarity, and for RGB-D at least verify_min_depth_agree of its pixels have a
  /// depth within 1 cm of its faces. Needs the database's textures.
  bool verify = true;
  int verify_min_inliers = 3;
  double verify_min_similarity = 0.7;
  double verify_min_depth_agree = 0.8;
  int verify_min_pixels = 150;  ///< face pixels (all views) a verified hypothesis needs
  /// Refine a hypothesis before it is scored (its keypoint fit, then the dense refinement of
  /// refine_dense.hpp), as a detection's pose is finally.
  bool verify_refine = true;
  /// ... when its similarity at the keypoint pose is at least this (the refinement costs more
  /// than the score, and most wrong hypotheses score far below).
  double verify_refine_above = 0.3;
  /// A detection that its keypoints accepted with fewer than 2 x min_inliers inliers is dropped
  /// when its similarity (over at least verify_min_pixels) is below this (-1: never).
  double verify_reject_below = 0.2;
  VerifyOptions verify_image;  ///< how the similarity is measured
  [[nodiscard]] std::string validate() const;
};

/// What the estimator works on: the rig (a scene's cameras and depth; objects are ignored) and
/// its images. Stereo: two cameras, colour[0] and colour[1]. RGB-D: one camera with `depth`
/// and colour[0] registered to the depth image.
struct DetectInput {
  Scene rig;
  std::vector<cv::Mat> colour;
  cv::Mat depth;  ///< CV_16UC1 for RGB-D, else empty
  [[nodiscard]] bool stereo() const { return colour.size() == 2; }
};

/// Checks the rig and the images (kind of rig, image sizes against the calibration, depth image
/// type): empty when they can be used, else what is wrong.
[[nodiscard]] std::string check_detect_input(const DetectInput& input);

/// A kept keypoint matched to the database, with its 3D point in the sensor frame.
struct Correspondence {
  int db_object = -1, db_point = -1;
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();
  int left = -1, right = -1;  ///< keypoint indices (right -1 for RGB-D)
  double depth_m = 0;         ///< RGB-D: measured depth along the camera axis, else 0
  bool guided = false;        ///< found by guided matching (not by the ratio test)
};

/// A sensor-frame 3D point of the image (stereo match or RGB-D keypoint with depth) that guided
/// matching may match to a database point.
struct Point3dCandidate {
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();
  int left = -1, right = -1;  ///< keypoint indices (right -1 for RGB-D)
  double depth_m = 0;
  float nearest_sq = 0;  ///< squared descriptor distance to the nearest database descriptor
};

/// Per database object: how far its matches got (docs/scene-detect.md "Why objects are missed").
struct ObjectMatchStats {
  int left_matches = 0;     ///< left keypoints whose database match (ratio test) is this object
  int correspondences = 0;  ///< stereo-consistent (RGB-D: with depth) matches
  int best_seed = 0;        ///< inliers of the best pose cluster before guided matching
  int best_guided = 0;      ///< inliers of the best hypothesis after guided matching
  int detected = 0;         ///< objects detected
};

struct PoseCluster {
  Pose sensor_from_object = Pose::Identity();
  std::vector<int> inliers;  ///< indices into Detection::correspondences
  int members = 0;           ///< hypotheses (triples) in the cluster
  double score = 0;          ///< inliers / matches of the object near the pose, in [0, 1]
};

struct DetectedObject {
  int db_object = -1;
  std::vector<PoseCluster> hypotheses;  ///< best first
  bool verified = false;   ///< accepted by hypothesis verification (not by its keypoints)
  bool has_score = false;  ///< `image` was measured (verification on)
  VerifyScore image;       ///< the best hypothesis' similarity with the image
};

/// A hypothesis that hypothesis verification scored (for the provenance and the bench).
struct VerifiedHypothesis {
  int db_object = -1;
  Pose sensor_from_object = Pose::Identity();
  int inliers = 0;
  VerifyScore image;
  bool accepted = false;
};

struct Detection {
  std::vector<cv::KeyPoint> keypoints[2];           ///< left (or colour) and right
  std::vector<std::pair<int, int>> stereo_matches;  ///< (left, right)
  std::vector<Correspondence> correspondences;      ///< ratio-test matches first, then guided ones
  std::vector<DetectedObject> objects;
  std::vector<ObjectMatchStats> object_stats;  ///< per database object
  std::vector<VerifiedHypothesis> verified;    ///< every hypothesis verification scored
  int rejected_by_verification = 0;            ///< keypoint detections the image contradicted
  bool has_table = false;
  Pose T_sensor_table = Pose::Identity();
  Eigen::Vector3d table_half_extents{0.6, 0.4, 0.02};
  int table_points = 0, table_inliers = 0;
  std::vector<std::string> warnings;
  /// Wall-clock seconds of the steps (SIFT, stereo, database, hypotheses, table), in order.
  std::vector<std::pair<std::string, double>> step_seconds;
};

/// Runs Algorithm 1. Throws ImagingError for invalid options or input (check_detect_input).
[[nodiscard]] Detection detect_objects(const DetectInput& input, const ObjectDb& db,
                                       const DetectOptions& options);

// --- the steps (stereo_match.cpp, pose_hypotheses.cpp, table_plane.cpp), for the tests

/// A database neighbour of an image descriptor: object, point, squared descriptor distance.
struct DbNeighbour {
  int object = -1, point = -1;
  float dist_sq = 0;
};

/// True when two database points are one face point (the same object, within 5 mm; the
/// database holds a face point from several views).
[[nodiscard]] bool same_db_point(const ObjectDb& db, int object_a, int point_a, int object_b,
                                 int point_b);

/// The database points (object, point) among the first `k` neighbours of each list (nearest
/// first) that are at most `factor` times that list's nearest one's descriptor distance, one per
/// face point (db_neighbours.cpp), in the order of the lists.
[[nodiscard]] std::vector<std::pair<int, int>> near_neighbours(
    const ObjectDb& db, const std::vector<const std::vector<DbNeighbour>*>& lists, int k,
    double factor);

/// Mutual best matches between left and right descriptors among pairs whose undistorted pixels
/// lie within options.epipolar_px of each other's epipolar lines, with the ratio test.
[[nodiscard]] std::vector<std::pair<int, int>> stereo_matches(
    const Scene& rig, const std::vector<cv::KeyPoint>& left, const cv::Mat& left_desc,
    const std::vector<cv::KeyPoint>& right, const cv::Mat& right_desc,
    const DetectOptions& options);

/// Sensor-frame points of stereo matches (cv::triangulatePoints on undistorted pixels).
[[nodiscard]] std::vector<Eigen::Vector3d> triangulate(const Scene& rig,
                                                       const std::vector<cv::Point2f>& left,
                                                       const std::vector<cv::Point2f>& right);

/// The pose clusters of one database object from its correspondences `corr` (indices into
/// `all`), best first.
[[nodiscard]] std::vector<PoseCluster> pose_clusters(const std::vector<Correspondence>& all,
                                                     const std::vector<int>& corr,
                                                     const DbObject& object,
                                                     const DetectOptions& options,
                                                     std::uint64_t seed);

/// Guided matching (guided_match.cpp): the candidates that `pose` puts within `tol` of a
/// database point of object `db_object` whose descriptor is close (options.guided_factor),
/// appended to `all` as guided correspondences (the nearest such database point each);
/// returns their indices into `all`. `on_surface` (when given) gets the number of candidates on
/// the box's surface (within `tol`).
[[nodiscard]] std::vector<int> guided_matches(const Pose& pose, const DbObject& object,
                                              int db_object,
                                              const std::vector<Point3dCandidate>& candidates,
                                              const cv::Mat& left_desc, const cv::Mat& right_desc,
                                              double tol, const DetectOptions& options,
                                              std::vector<Correspondence>& all,
                                              int* on_surface = nullptr);

/// Stereo free-space check (free_space.cpp): of the sensor-frame `points` whose ray from `eye`
/// (the camera centre, sensor frame) enters the box at `sensor_from_object`, the fraction that
/// lie more than `behind_m` beyond the box's front surface (the camera sees through the box
/// there), among those not more than `behind_m` in front of it (occluders say nothing); 0 when
/// no such point. `hits` (when given) gets the number of such points.
[[nodiscard]] double see_through_points(const Pose& sensor_from_object,
                                        const Eigen::Vector3d& half_extents,
                                        const Eigen::Vector3d& eye,
                                        const std::vector<Eigen::Vector3d>& points, double behind_m,
                                        int* hits = nullptr);

/// Rigid transform (Umeyama, no scale) taking model points onto sensor points (3 x N each).
[[nodiscard]] Pose rigid_fit(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& sensor);
/// rigid_fit of `object`'s database points onto the sensor points of the correspondences `idx`
/// (indices into `all`).
[[nodiscard]] Pose fit_correspondences(const std::vector<int>& idx,
                                       const std::vector<Correspondence>& all,
                                       const DbObject& object);

/// A hypothesis that its keypoints alone did not accept (too few guided inliers, or failing
/// min_score or the own-inliers rule of a further object).
struct LowHypothesis {
  int db_object = -1;
  PoseCluster cluster;
};

/// Hypothesis verification (verify_step.cpp): scores every detected object's best pose with the
/// image (DetectedObject::image), then tries the hypotheses of `low`, most inliers first: one
/// that passes `checks` (table and free space), is not at an object detected already (of its
/// database object within the box's half diagonal, or boxes nested: a centre inside the other
/// box), has at least verify_min_inliers inliers of no detected object, and whose similarity
/// with the image (verify.hpp; what detected boxes nearer the camera hide left out) passes the
/// thresholds of `options` becomes a detected object (`verified`). Every scored hypothesis is
/// recorded in det.verified.
void verify_hypotheses(Detection& det, const DetectInput& input, const ObjectDb& db,
                       const DetectOptions& options, std::vector<LowHypothesis> low,
                       const std::function<bool(const PoseCluster&, const DbObject&)>& checks);

struct PlaneFit {
  bool found = false;
  Pose T_sensor_table = Pose::Identity();
  Eigen::Vector3d half_extents{0.6, 0.4, 0.02};
  int inliers = 0;
};
/// The dominant plane of sensor-frame points (RANSAC, then least squares on the inliers) as a
/// table frame: z along the normal towards the camera, origin at the inliers' centroid, x along
/// the sensor's x axis projected into the plane; the table's extent covers the inliers.
[[nodiscard]] PlaneFit fit_table_plane(const std::vector<Eigen::Vector3d>& points,
                                       const DetectOptions& options);

// --- output (detect_scene.cpp, debug_draw.cpp)

/// A version-2 scene of the rig's cameras and depth model alone (no table pose, no objects): what
/// the detection scene and the verification's refinement scene start from.
[[nodiscard]] Scene rig_cameras(const Scene& rig);

/// The detection as a version-2 scene: the rig's cameras with `image_paths` (as written into
/// the file), the table, one object per detected object (class and box from the database, best
/// hypothesis as `pose`, the others as `hypotheses`, the inlier keypoints in every view and
/// their depths, `score`, and `extra` with the database object and match counts).
[[nodiscard]] Scene detection_scene(const Detection& det, const DetectInput& input,
                                    const ObjectDb& db,
                                    const std::vector<std::string>& image_paths);

/// The pictures of the paper's pose-estimation figure as (file name, PNG bytes): stereo
/// matches, database matches per object (left and right), hypotheses over the left image;
/// and `matches.json`, every database match (object, model and sensor point, left pixel).
[[nodiscard]] std::vector<std::pair<std::string, std::vector<unsigned char>>> debug_pictures(
    const Detection& det, const DetectInput& input, const ObjectDb& db);

}  // namespace ksmc::scene
