#include "scene/imaging/detect.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "scene/imaging/descriptor_index.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/model/camera.hpp"

namespace ksmc::scene {
namespace {

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Features sift_features(const cv::Mat& bgr, const DetectOptions& options) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  Features f;
  cv::SIFT::create(0, 3, options.sift_contrast)
      ->detectAndCompute(grey, cv::noArray(), f.keypoints, f.descriptors);
  return f;
}

/// Database match (object, point) per query descriptor that passes the ratio test, else
/// (-1, -1); `nearest` (when given) gets every query's nearest neighbour. The database holds each
/// face point from several views, so the second neighbour for the ratio test is the nearest one of
/// another object or more than 5 mm from the first.
std::vector<std::pair<int, int>> match_database(
    const cv::Mat& query, const ObjectDb& db, const std::vector<std::pair<int, int>>& owner,
    const DescriptorIndex& index, int checks, double ratio,
    std::vector<std::pair<int, int>>* nearest = nullptr, std::vector<float>* nearest_sq = nullptr,
    std::vector<std::vector<DbNeighbour>>* knn = nullptr) {
  std::vector<std::pair<int, int>> out(static_cast<std::size_t>(query.rows), {-1, -1});
  if (nearest != nullptr) nearest->assign(out.size(), {-1, -1});
  if (nearest_sq != nullptr) nearest_sq->assign(out.size(), 0.0F);
  if (knn != nullptr) knn->assign(out.size(), {});
  if (query.empty() || owner.size() < 2) return out;
  constexpr int kNeighbours = 12;
  const int k = std::min<int>(kNeighbours, static_cast<int>(owner.size()));
  cv::Mat idx, dist;
  index.knn_search(query, k, checks, idx, dist);
  for (int i = 0; i < query.rows; ++i) {
    const auto best = owner[static_cast<std::size_t>(idx.at<int>(i, 0))];
    if (nearest != nullptr) (*nearest)[static_cast<std::size_t>(i)] = best;
    if (nearest_sq != nullptr) (*nearest_sq)[static_cast<std::size_t>(i)] = dist.at<float>(i, 0);
    if (knn != nullptr)
      for (int j = 0; j < k && idx.at<int>(i, j) >= 0; ++j) {
        const auto nb = owner[static_cast<std::size_t>(idx.at<int>(i, j))];
        (*knn)[static_cast<std::size_t>(i)].push_back({nb.first, nb.second, dist.at<float>(i, j)});
      }
    const Eigen::Vector3d p = db.objects[static_cast<std::size_t>(best.first)].point(best.second);
    float second = -1;  // squared L2, as FLANN gives it
    for (int j = 1; j < k && second < 0; ++j) {
      const int n = idx.at<int>(i, j);
      if (n < 0) break;
      const auto other = owner[static_cast<std::size_t>(n)];
      if (other.first != best.first ||
          (db.objects[static_cast<std::size_t>(other.first)].point(other.second) - p).norm() >
              0.005)
        second = dist.at<float>(i, j);
    }
    // No other point among the neighbours: a descriptor that many views share (a flat, generic
    // patch), not a distinctive one.
    if (second < 0 || dist.at<float>(i, 0) > ratio * ratio * second) continue;
    out[static_cast<std::size_t>(i)] = best;
  }
  return out;
}

/// True when two database matches are the same face point (one object, within 5 mm).
bool same_point(const ObjectDb& db, const std::pair<int, int>& a, const std::pair<int, int>& b) {
  return same_db_point(db, a.first, a.second, b.first, b.second);
}

/// The measured depth at a keypoint: the median of the valid depths in its 3 x 3 neighbourhood
/// (0 when fewer than 5 are valid).
double depth_at(const cv::Mat& depth, const cv::Point2f& p, double scale) {
  const int cx = static_cast<int>(std::lround(p.x)), cy = static_cast<int>(std::lround(p.y));
  std::vector<double> v;
  for (int y = cy - 1; y <= cy + 1; ++y)
    for (int x = cx - 1; x <= cx + 1; ++x)
      if (x >= 0 && y >= 0 && x < depth.cols && y < depth.rows && depth.at<std::uint16_t>(y, x) > 0)
        v.push_back(depth.at<std::uint16_t>(y, x) * scale);
  if (v.size() < 5) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Eigen::Vector3d back_project(const Camera& cam, const cv::Point2f& p, double z) {
  const Eigen::Vector3d ray = cam.K.inverse() * Eigen::Vector3d(p.x, p.y, 1.0);
  return cam.T_sensor_camera * (ray * z);
}

/// RGB-D: the back-projected points of every 8th pixel of the depth image (with a depth).
std::vector<Eigen::Vector3d> depth_points(const DetectInput& input, const DetectOptions& options) {
  std::vector<Eigen::Vector3d> pts;
  const Camera& cam = input.rig.camera_at(0);
  for (int y = 4; y < input.depth.rows; y += 8)
    for (int x = 4; x < input.depth.cols; x += 8) {
      const double z = input.depth.at<std::uint16_t>(y, x) * options.depth_scale;
      if (z > 0) pts.push_back(back_project(cam, cv::Point2f(x, y), z));
    }
  return pts;
}

bool inside_any(const Eigen::Vector3d& p, const std::vector<DetectedObject>& objects,
                const ObjectDb& db, double margin) {
  for (const auto& o : objects) {
    const Pose& pose = o.hypotheses.front().sensor_from_object;
    const Eigen::Vector3d q = pose.inverse() * p;
    const Eigen::Vector3d h = db.objects[static_cast<std::size_t>(o.db_object)].half_extents;
    if ((q.cwiseAbs() - h).maxCoeff() <= margin) return true;
  }
  return false;
}

/// Guided refinement of a pose cluster: guided matches at the pose, refit, again with a tighter
/// tolerance. Returns the number of guided inliers; the cluster takes the refined pose, inliers
/// and score when there are any.
int refine_guided(PoseCluster& pc, const DbObject& object, int db_object,
                  const std::vector<Point3dCandidate>& candidates, const cv::Mat& left_desc,
                  const cv::Mat& right_desc, const DetectOptions& options,
                  std::vector<Correspondence>& all) {
  Pose pose = pc.sensor_from_object;
  std::vector<int> inl;
  int surface = 0;
  for (int round = 0; round < 3; ++round) {
    const double tol = round == 0 ? options.inlier_m : options.inlier_m * 0.6;
    int on = 0;
    std::vector<int> next = guided_matches(pose, object, db_object, candidates, left_desc,
                                           right_desc, tol, options, all, &on);
    if (next.size() < 3) break;
    inl = std::move(next);
    surface = on;
    pose = fit_correspondences(inl, all, object);
  }
  if (inl.empty()) return 0;
  pc.sensor_from_object = pose;
  pc.inliers = std::move(inl);
  pc.score = surface > 0 ? std::min(1.0, static_cast<double>(pc.inliers.size()) / surface) : 0.0;
  return static_cast<int>(pc.inliers.size());
}

/// RGB-D free-space check: the fraction of sample points on the box's faces that face the camera
/// (projected into the image, with a measured depth) behind which the depth image sees further
/// than 2 cm: a box there would hide what the camera sees. 0 when no sample has a depth.
double see_through_fraction(const Pose& sensor_from_object, const Eigen::Vector3d& h,
                            const Camera& cam, const cv::Mat& depth, double scale) {
  const Pose cam_from_object = cam.T_sensor_camera.inverse() * sensor_from_object;
  const Eigen::Vector3d eye = cam_from_object.inverse().translation();  // camera in box frame
  int valid = 0, through = 0;
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    const double sgn = face % 2 == 0 ? 1.0 : -1.0;
    if (sgn * (eye[a] - sgn * h[a]) <= 0) continue;  // faces away from the camera
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 7; ++j) {
        Eigen::Vector3d q;
        q[a] = sgn * h[a];
        q[b] = h[b] * (-0.85 + 1.7 * i / 6.0);
        q[c] = h[c] * (-0.85 + 1.7 * j / 6.0);
        const Eigen::Vector3d pc = cam_from_object * q;
        if (!(pc.z() > 0)) continue;
        const Eigen::Vector3d px = cam.K * pc;
        const int u = static_cast<int>(std::lround(px.x() / px.z()));
        const int v = static_cast<int>(std::lround(px.y() / px.z()));
        if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
        const double z = depth.at<std::uint16_t>(v, u) * scale;
        if (!(z > 0)) continue;
        ++valid;
        if (z > pc.z() + 0.02) ++through;
      }
  }
  return valid > 0 ? static_cast<double>(through) / valid : 0.0;
}

}  // namespace

std::string DetectOptions::validate() const {
  if (!(db_ratio > 0 && db_ratio <= 1)) return "db_ratio: expected 0 < r <= 1";
  if (!(stereo_ratio > 0 && stereo_ratio <= 1)) return "stereo_ratio: expected 0 < r <= 1";
  if (!(epipolar_px > 0)) return "epipolar_px: expected a positive number";
  if (iterations < 1 || iterations > 100000) return "iterations: expected 1..100000";
  if (!(inlier_m > 0 && inlier_m < 1)) return "inlier_m: expected 0 < d < 1 m";
  if (min_inliers < 3) return "min_inliers: expected at least 3";
  if (!(sift_contrast > 0 && sift_contrast < 1)) return "sift_contrast: expected 0 < c < 1";
  if (index_trees < 1 || index_trees > 16) return "index_trees (--index-trees): expected 1..16";
  if (index_checks < 1 || index_checks > 4096)
    return "index_checks (--index-checks): expected 1..4096";
  if (!(min_score >= 0 && min_score <= 1)) return "min_score: expected 0..1";
  if (!(max_see_through >= 0 && max_see_through <= 1)) return "max_see_through: expected 0..1";
  if (!(max_see_through_stereo >= 0 && max_see_through_stereo <= 1))
    return "max_see_through_stereo (--max-see-through-stereo): expected 0..1";
  if (seed_inliers < 3) return "seed_inliers: expected at least 3";
  if (!(guided_factor >= 1)) return "guided_factor: expected at least 1";
  if (!(depth_scale > 0)) return "depth_scale: expected a positive number";
  if (max_hypotheses < 1) return "max_hypotheses: expected at least 1";
  if (knn_candidates < 0 || knn_candidates > 12)
    return "knn_candidates (--knn-candidates): expected 0..12";
  if (!(knn_factor >= 1 && knn_factor <= 4)) return "knn_factor (--knn-factor): expected 1..4";
  if (verify_min_inliers < 3)
    return fmt::format("verify_min_inliers (--verify-min-inliers): expected at least 3, got {}",
                       verify_min_inliers);
  if (!(verify_min_similarity >= -1 && verify_min_similarity <= 1))
    return "verify_min_similarity (--verify-min-similarity): expected -1..1";
  if (!(verify_min_depth_agree >= 0 && verify_min_depth_agree <= 1))
    return "verify_min_depth_agree (--verify-min-depth-agree): expected 0..1";
  if (!(verify_reject_below >= -1 && verify_reject_below <= 1))
    return "verify_reject_below (--verify-reject-below): expected -1..1";
  if (!(verify_refine_above >= -1 && verify_refine_above <= 1))
    return "verify_refine_above: expected -1..1";
  if (verify_min_pixels < 1) return "verify_min_pixels (--verify-min-pixels): expected at least 1";
  if (const std::string bad = verify_image.validate(); !bad.empty()) return "verification: " + bad;
  return {};
}

std::string check_detect_input(const DetectInput& in) {
  const Scene& rig = in.rig;
  const std::size_t cams = rig.num_cameras();
  if (cams == 0) return "the calibration has no camera";
  const bool rgbd = rig.depth.has_value();
  if (rgbd && (cams != 1 || rig.depth->camera != 0))
    return "RGB-D needs one camera with the depth section on it; rigs of several cameras with "
           "depth are not supported yet";
  if (!rgbd && cams != 2)
    return fmt::format(
        "the calibration has {} camera(s): pose estimation needs a stereo pair (two cameras) or "
        "an RGB-D camera (one camera and a `depth` section); a single colour camera is not "
        "supported yet",
        cams);
  const std::size_t want = rgbd ? 1 : 2;
  if (in.colour.size() != want)
    return fmt::format("expected {} colour image(s), got {}", want, in.colour.size());
  for (std::size_t c = 0; c < want; ++c) {
    const Camera& cam = rig.camera_at(c);
    const cv::Mat& img = in.colour[c];
    if (img.cols != cam.width || img.rows != cam.height)
      return fmt::format("image {} is {} x {} pixels but camera '{}' of the calibration is {} x {}",
                         c + 1, img.cols, img.rows, cam.id, cam.width, cam.height);
    if (const std::string bad = camera_projection_error(cam); !bad.empty())
      return "camera '" + cam.id + "': " + bad;
  }
  if (rgbd) {
    if (in.depth.empty()) return "an RGB-D calibration needs a depth image";
    if (in.depth.type() != CV_16UC1) return "the depth image must be 16-bit grey";
    if (in.depth.size() != in.colour[0].size())
      return fmt::format("the depth image is {} x {} pixels but the colour image is {} x {}",
                         in.depth.cols, in.depth.rows, in.colour[0].cols, in.colour[0].rows);
  }
  return {};
}

Detection detect_objects(const DetectInput& input, const ObjectDb& db,
                         const DetectOptions& options) {
  if (const std::string bad = options.validate(); !bad.empty())
    throw ImagingError("invalid detect option: " + bad);
  if (const std::string bad = check_detect_input(input); !bad.empty()) throw ImagingError(bad);
  if (db.num_keypoints() < 2) throw ImagingError("the object database has no keypoints");
  Detection det;
  auto last = std::chrono::steady_clock::now();
  auto step = [&](const char* name) {
    const auto now = std::chrono::steady_clock::now();
    det.step_seconds.emplace_back(name, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  // Step 1: SIFT keypoints.
  std::vector<Features> f;
  for (const auto& img : input.colour) f.push_back(sift_features(img, options));
  for (std::size_t c = 0; c < f.size(); ++c) {
    det.keypoints[c] = f[c].keypoints;
    if (f[c].keypoints.empty())
      det.warnings.push_back(fmt::format("image {} has no SIFT keypoints", c + 1));
  }
  step("sift");
  // Step 2: the database's descriptors in one FLANN index (KD-trees, seeded).
  const cv::Mat all_desc = database_descriptors(db);
  std::vector<std::pair<int, int>> owner;
  for (std::size_t o = 0; o < db.objects.size(); ++o)
    for (int i = 0; i < db.objects[o].num_keypoints(); ++i)
      owner.emplace_back(static_cast<int>(o), i);
  // The database's saved index when it has the trees asked for, else one built now.
  std::unique_ptr<DescriptorIndex> index = DescriptorIndex::load(all_desc, db.saved_index);
  if (index == nullptr || index->trees() != options.index_trees)
    index = std::make_unique<DescriptorIndex>(all_desc, options.index_trees, options.seed);
  step("database index");
  det.object_stats.assign(db.objects.size(), {});
  std::vector<Point3dCandidate> candidates;  // every 3D point, for guided matching
  if (input.stereo()) {
    det.stereo_matches = stereo_matches(input.rig, f[0].keypoints, f[0].descriptors, f[1].keypoints,
                                        f[1].descriptors, options);
    step("stereo matches");
    cv::Mat ql, qr;
    std::vector<cv::Point2f> pl, pr;
    for (const auto& [l, r] : det.stereo_matches) {
      ql.push_back(f[0].descriptors.row(l));
      qr.push_back(f[1].descriptors.row(r));
      pl.push_back(f[0].keypoints[static_cast<std::size_t>(l)].pt);
      pr.push_back(f[1].keypoints[static_cast<std::size_t>(r)].pt);
    }
    std::vector<std::pair<int, int>> nl, nr;
    std::vector<float> dl, dr;
    std::vector<std::vector<DbNeighbour>> kl, kr;
    const bool knn = options.knn_candidates > 0;
    const auto ml = match_database(ql, db, owner, *index, options.index_checks, options.db_ratio,
                                   &nl, &dl, knn ? &kl : nullptr);
    const auto mr = match_database(qr, db, owner, *index, options.index_checks, options.db_ratio,
                                   &nr, &dr, knn ? &kr : nullptr);
    const std::vector<Eigen::Vector3d> X = triangulate(input.rig, pl, pr);
    for (std::size_t k = 0; k < X.size(); ++k) {
      if (!(X[k].z() > 0 && X[k].z() < 10)) continue;
      candidates.push_back({X[k], det.stereo_matches[k].first, det.stereo_matches[k].second, 0.0,
                            std::min(dl[k], dr[k])});
      // Left and right: the same database point (nearest neighbours; one of them passes the
      // ratio test).
      const bool left_ok = ml[k].first >= 0, right_ok = mr[k].first >= 0;
      if (left_ok) ++det.object_stats[static_cast<std::size_t>(ml[k].first)].left_matches;
      const bool ratio_ok = (left_ok || right_ok) && same_point(db, nl[k], nr[k]);
      if (ratio_ok) {
        det.correspondences.push_back({nl[k].first, nl[k].second, X[k], det.stereo_matches[k].first,
                                       det.stereo_matches[k].second, 0.0});
      }
      if (!knn) continue;
      // Candidates beyond the ratio test: face points near either keypoint's descriptor.
      for (const auto& [o, p] :
           near_neighbours(db, {&kl[k], &kr[k]}, options.knn_candidates, options.knn_factor)) {
        if (ratio_ok && same_db_point(db, o, p, nl[k].first, nl[k].second)) continue;
        det.correspondences.push_back(
            {o, p, X[k], det.stereo_matches[k].first, det.stereo_matches[k].second, 0.0});
      }
    }
  } else {
    const Camera& cam = input.rig.camera_at(0);
    std::vector<float> d0;
    std::vector<std::vector<DbNeighbour>> k0;
    const bool knn = options.knn_candidates > 0;
    const auto m = match_database(f[0].descriptors, db, owner, *index, options.index_checks,
                                  options.db_ratio, nullptr, &d0, knn ? &k0 : nullptr);
    for (std::size_t k = 0; k < m.size(); ++k) {
      const cv::Point2f p = f[0].keypoints[k].pt;
      const double z = depth_at(input.depth, p, options.depth_scale);
      if (z > 0) candidates.push_back({back_project(cam, p, z), static_cast<int>(k), -1, z, d0[k]});
      if (knn && z > 0)
        for (const auto& [o, pt] :
             near_neighbours(db, {&k0[k]}, options.knn_candidates, options.knn_factor))
          if (m[k].first < 0 || !same_db_point(db, o, pt, m[k].first, m[k].second))
            det.correspondences.push_back(
                {o, pt, back_project(cam, p, z), static_cast<int>(k), -1, z});
      if (m[k].first < 0) continue;
      ++det.object_stats[static_cast<std::size_t>(m[k].first)].left_matches;
      if (!(z > 0)) continue;
      det.correspondences.push_back(
          {m[k].first, m[k].second, back_project(cam, p, z), static_cast<int>(k), -1, z});
    }
  }
  step("database matches");
  if (det.correspondences.empty())
    det.warnings.push_back("no keypoint matched the object database");
  const std::size_t ratio_matches = det.correspondences.size();
  for (std::size_t k = 0; k < ratio_matches; ++k)
    ++det.object_stats[static_cast<std::size_t>(det.correspondences[k].db_object)].correspondences;
  // The stereo points and the left camera's centre, for the free-space check.
  // Every 3D point of the scene (stereo: the triangulated stereo matches; RGB-D: every 8th pixel
  // of the depth image), for the free-space check and both table fits.
  std::vector<Eigen::Vector3d> points3d;
  if (input.stereo()) {
    for (const auto& c : candidates) points3d.push_back(c.sensor);
  } else {
    points3d = depth_points(input, options);
  }
  // A first table plane from every 3D point: an object stands on or above it, so a hypothesis
  // whose box centre is below it (a box pose through the table cloth's spots) is not there.
  PlaneFit first_table;
  if (options.table_check) first_table = fit_table_plane(points3d, options);
  const Pose table_from_sensor = first_table.T_sensor_table.inverse();
  const Eigen::Vector3d eye = input.rig.camera_at(0).T_sensor_camera.translation();
  DetectOptions seed_options = options;
  seed_options.min_inliers = std::min(options.seed_inliers, options.min_inliers);
  // The checks of step 6 against what the image shows of the scene: the box stands on or above
  // the first table plane, and neither camera sees through it (free space).
  auto free_space_ok = [&](const PoseCluster& c, const DbObject& obj) {
    if (first_table.found && (table_from_sensor * c.sensor_from_object.translation()).z() < 0)
      return false;
    // Stereo: a box through which the left camera sees stereo points is not there.
    if (input.stereo() && options.max_see_through_stereo < 1) {
      int hits = 0;
      const double through =
          see_through_points(c.sensor_from_object, obj.half_extents, eye, points3d, 0.02, &hits);
      if (hits >= 4 && through > options.max_see_through_stereo) return false;
    }
    // RGB-D: a box through which the depth image sees is not there.
    return input.stereo() ||
           see_through_fraction(c.sensor_from_object, obj.half_extents, input.rig.camera_at(0),
                                input.depth, options.depth_scale) <= options.max_see_through;
  };
  std::vector<LowHypothesis> low;  // for hypothesis verification
  // Steps 3-9: per database object, hypotheses from triples, clustered and refined.
  for (std::size_t o = 0; o < db.objects.size(); ++o) {
    std::vector<int> corr;
    for (std::size_t k = 0; k < ratio_matches; ++k)
      if (det.correspondences[k].db_object == static_cast<int>(o))
        corr.push_back(static_cast<int>(k));
    const DbObject& obj = db.objects[o];
    ObjectMatchStats& stats = det.object_stats[o];
    std::vector<PoseCluster> seeds =
        pose_clusters(det.correspondences, corr, obj, seed_options, options.seed * 1000 + o);
    // Guided matching from each seed pose; then clusters that became one pose are one.
    std::vector<PoseCluster> clusters;
    for (auto& c : seeds) {
      stats.best_seed = std::max(stats.best_seed, static_cast<int>(c.inliers.size()));
      const int guided = refine_guided(c, obj, static_cast<int>(o), candidates, f[0].descriptors,
                                       input.stereo() ? f[1].descriptors : cv::Mat(), options,
                                       det.correspondences);
      stats.best_guided = std::max(stats.best_guided, guided);
      if (guided < options.min_inliers) {
        if (options.verify && guided >= options.verify_min_inliers)
          low.push_back({static_cast<int>(o), std::move(c)});
        continue;
      }
      bool dup = false;
      for (const auto& u : clusters)
        if ((u.sensor_from_object.translation() - c.sensor_from_object.translation()).norm() <
                options.cluster_m / 4 &&
            Eigen::AngleAxisd(u.sensor_from_object.linear().transpose() *
                              c.sensor_from_object.linear())
                        .angle() *
                    180.0 / 3.141592653589793 <
                options.cluster_deg / 4)
          dup = true;
      if (!dup) clusters.push_back(std::move(c));
    }
    std::stable_sort(clusters.begin(), clusters.end(),
                     [](const PoseCluster& a, const PoseCluster& b) {
                       return a.inliers.size() > b.inliers.size();
                     });
    // Clusters near an earlier one (centres closer than the box's half diagonal) are its other
    // hypotheses; the rest are further objects with the same texture, when at least
    // min_inliers of their inliers belong to no earlier object (else they are a wrong pose
    // through some of its points, and dropped).
    std::vector<DetectedObject> found;
    std::vector<bool> claimed(det.keypoints[0].size(), false);  // by left keypoint
    for (auto& c : clusters) {
      DetectedObject* home = nullptr;
      for (auto& d : found)
        if ((d.hypotheses.front().sensor_from_object.translation() -
             c.sensor_from_object.translation())
                .norm() < obj.half_extents.norm())
          home = &d;
      if (!free_space_ok(c, obj)) continue;
      if (home == nullptr) {
        // A new object with few inliers needs most points on its box to agree with it.
        if (static_cast<int>(c.inliers.size()) < 2 * options.min_inliers &&
            c.score < options.min_score) {
          if (options.verify) low.push_back({static_cast<int>(o), std::move(c)});
          continue;
        }
        int own = 0;
        for (int k : c.inliers)
          own += claimed[static_cast<std::size_t>(
                     det.correspondences[static_cast<std::size_t>(k)].left)]
                     ? 0
                     : 1;
        if (own < options.min_inliers) {
          if (options.verify) low.push_back({static_cast<int>(o), std::move(c)});
          continue;
        }
        found.push_back({static_cast<int>(o), {}});
        home = &found.back();
        for (int k : c.inliers)
          claimed[static_cast<std::size_t>(det.correspondences[static_cast<std::size_t>(k)].left)] =
              true;
      }
      if (static_cast<int>(home->hypotheses.size()) < options.max_hypotheses)
        home->hypotheses.push_back(std::move(c));
    }
    stats.detected = static_cast<int>(found.size());
    for (auto& d : found) det.objects.push_back(std::move(d));
  }
  step("pose hypotheses");
  if (options.verify) verify_hypotheses(det, input, db, options, low, free_space_ok);
  step("verification");
  // The table: the dominant plane of the 3D points that lie on no detected object.
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : points3d)
    if (!inside_any(p, det.objects, db, 0.01)) pts.push_back(p);
  const PlaneFit plane = fit_table_plane(pts, options);
  det.table_points = static_cast<int>(pts.size());
  det.has_table = plane.found;
  det.T_sensor_table = plane.T_sensor_table;
  det.table_half_extents = plane.half_extents;
  det.table_inliers = plane.inliers;
  step("table plane");
  return det;
}

}  // namespace ksmc::scene
