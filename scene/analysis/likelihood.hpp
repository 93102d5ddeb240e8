#pragma once
/// The likelihood p(D|M) of a pose hypothesis (paper, "Calculation of Likelihood"): the model
/// keypoints of every object are projected with the scene's camera and compared with their matched
/// image points under a Gaussian with sigma_x, sigma_y (the scene's keypoint_sigma_px, paper:
/// 1 px), a product over all matched keypoints, computed as a sum of logs (a 200-keypoint
/// likelihood is about e^-194 even at the true pose).
///
/// An object without keypoints has no image evidence; a Gaussian pose prior around its measured
/// pose stands in for its term (LikelihoodOptions documents the sigmas), so the chain can move it
/// only as far as the knowledge prior pays for.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

struct LikelihoodOptions {
  /// Pose prior for objects without keypoints: std. dev. of the rotation error (the norm of the
  /// axis-angle vector log(R_measured^T R) is Gaussian per axis with this sigma), radians.
  /// Default 0.035 rad (2 degrees), the order of a pose estimator's rotation error.
  double pose_prior_rot_rad = 0.035;
  /// Same for the translation, per axis, metres. Default 0.004 m (4 mm).
  double pose_prior_trans_m = 0.004;
  /// Returns the name of the first invalid field with a reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// log p(D|M) per object and in total. Built once per scene; evaluation only reads.
class Likelihood {
 public:
  /// Throws std::invalid_argument for invalid options or a camera that cannot project.
  Likelihood(const Scene& scene, const LikelihoodOptions& options = {});

  /// log-likelihood term of object i at `pose_table` (table frame). -inf when a keypoint falls
  /// behind the camera.
  [[nodiscard]] double object_log_likelihood(std::size_t i, const Pose& pose_table) const;
  /// Sum over all objects.
  [[nodiscard]] double log_likelihood(std::span<const Pose> poses_table) const;

  /// True when object i is scored by keypoints (false: by the pose prior).
  [[nodiscard]] bool uses_keypoints(std::size_t i) const { return objects_[i].model.cols() > 0; }
  [[nodiscard]] std::size_t num_objects() const { return objects_.size(); }
  /// Root-mean-square reprojection error of object i in pixels (NaN without keypoints).
  [[nodiscard]] double rms_reprojection_px(std::size_t i, const Pose& pose_table) const;

 private:
  struct ObjectTerm {
    Eigen::Matrix3Xd model;  ///< model keypoints, object frame
    Eigen::Matrix2Xd image;  ///< matched pixels
    Pose measured = Pose::Identity();
  };
  Camera camera_;
  Pose T_sensor_table_ = Pose::Identity();
  LikelihoodOptions options_;
  std::vector<ObjectTerm> objects_;
  double inv_2sx2_ = 0.5, inv_2sy2_ = 0.5;
  double log_norm_per_point_ = 0;  ///< -log(2 pi sigma_x sigma_y)
  double log_norm_pose_ = 0;       ///< normalizer of the 6-d pose prior
};

}  // namespace ksmc::scene
