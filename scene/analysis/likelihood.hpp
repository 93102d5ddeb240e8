#pragma once
/// The likelihood p(D|M) of a pose hypothesis (paper, "Calculation of Likelihood"): the model
/// keypoints of every object are projected with each camera of the rig that sees them and
/// compared with their matched image points under a Gaussian with sigma_x, sigma_y (the camera's
/// keypoint_sigma_px, paper: 1 px); each measured depth (RGB-D) is compared with the depth of the
/// model point along the depth camera's optical axis under a Gaussian of sigma c0 + c2 z^2 (z the
/// measured depth). A product over all observations, computed as a sum of logs.
///
/// `robust` replaces each observation's Gaussian by a Gaussian-uniform mixture: with probability
/// 1 - F the observation is the Gaussian one, with probability F (the outlier fraction) it is
/// anywhere in the image (density 1 / (width height)) or anywhere in the depth range
/// (density 1 / depth_outlier_range_m). A wrong SIFT match then costs at most -log F instead of
/// its squared error (docs/scene-sensors.md).
///
/// An object without observations has no image evidence; a Gaussian pose prior around its
/// estimate stands in for its term (LikelihoodOptions documents the sigmas): a mixture over the
/// estimate and its hypotheses weighted by their scores, so the chain can move it only as far as
/// the knowledge prior pays for. With PosePriorScope::All every observed object's term also
/// multiplies in the same pose term: the pose estimator's output is a measurement of its own
/// (its error independent of the keypoints' noise), which pins the depth a monocular camera
/// with few keypoints leaves open (docs/scene-sensors.md, "The estimate as an observation").

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

enum class LikelihoodModel {
  Gaussian,  ///< the paper's Gaussian sensor model
  Robust,    ///< Gaussian-uniform mixture per observation
};
[[nodiscard]] std::optional<LikelihoodModel> parse_likelihood_model(const std::string& name);
[[nodiscard]] const char* likelihood_model_name(LikelihoodModel m);

/// Which objects the Gaussian pose prior around the estimate (and its hypotheses) scores.
enum class PosePriorScope {
  Unobserved,  ///< only objects without observations (their only term)
  All,         ///< every object: observed ones get it on top of their observations' terms
};
[[nodiscard]] std::optional<PosePriorScope> parse_pose_prior_scope(const std::string& name);
[[nodiscard]] const char* pose_prior_scope_name(PosePriorScope s);

struct LikelihoodOptions {
  /// Pose prior for objects without keypoints: std. dev. of the rotation error (the norm of the
  /// axis-angle vector log(R_measured^T R) is Gaussian per axis with this sigma), radians.
  /// Default 0.035 rad (2 degrees), the order of a pose estimator's rotation error.
  double pose_prior_rot_rad = 0.035;
  /// Same for the translation, per axis, metres. Default 0.004 m (4 mm).
  double pose_prior_trans_m = 0.004;
  /// The translation's sigma along the line of sight (from the first camera's centre through the
  /// anchor's centre), metres; pose_prior_trans_m stays the sigma across it. A pose estimated
  /// from one image fixes depth worse than the position across the view, so its error is larger
  /// along the line of sight. 0 (default): pose_prior_trans_m, the isotropic Gaussian.
  double pose_prior_depth_m = 0;
  /// Heavy tail along the line of sight: the translation's component along it follows a
  /// Student-t with this many degrees of freedom instead of the Gaussian, scaled so that its
  /// curvature at the estimate is the Gaussian's (the Laplace covariances, hence the evidence
  /// tolerances, stay as they are), while an estimate several sigma off along the ray (what a
  /// monocular estimator gets wrong) costs the logarithm of the distance, not its square, and the
  /// knowledge prior can move the object to where it rests. 0 (default): the Gaussian.
  double pose_prior_depth_dof = 0;
  /// Default Unobserved (the library's earlier behaviour; right when the estimator derived the
  /// pose from the same keypoints, which All would count twice). The CLI's default is All
  /// (measured in docs/scene-eval.md).
  PosePriorScope pose_prior_scope = PosePriorScope::Unobserved;
  /// Heavy-tailed pose prior (issue #14, miss 3 of docs/scene-eval.md): the pose term becomes a
  /// mixture (1 - f) N(sigma) + f N(broad_scale x sigma) per anchor, so that an estimate three
  /// sigma off no longer holds the box against its keypoints. Default 0: the Gaussian.
  double pose_prior_broad_fraction = 0;
  /// The broad component's sigmas over the narrow ones. Default 4.
  double pose_prior_broad_scale = 4;
  /// Default gaussian: on clean keypoints it is exactly the paper's model, and robust costs
  /// nothing there either (docs/scene-sensors.md measures both).
  LikelihoodModel model = LikelihoodModel::Gaussian;
  /// Robust: the prior probability that an observation is an outlier. Default 0.1
  /// (docs/scene-sensors.md chose it by measurement).
  double outlier_fraction = 0.1;
  /// Robust: the range over which an outlier depth is uniform, metres. Default 10 m (a
  /// Kinect-class sensor measures 0.5 to 8 m).
  double depth_outlier_range_m = 10.0;
  /// Returns the name of the first invalid field with a reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// log p(D|M) per object and in total. Built once per scene; evaluation only reads.
class Likelihood {
 public:
  /// Throws std::invalid_argument for invalid options or a camera that cannot project.
  Likelihood(const Scene& scene, const LikelihoodOptions& options = {});

  /// log-likelihood term of object i at `pose_table` (table frame). -inf when a keypoint falls
  /// behind a camera that sees it.
  [[nodiscard]] double object_log_likelihood(std::size_t i, const Pose& pose_table) const;
  /// Sum over all objects.
  [[nodiscard]] double log_likelihood(std::span<const Pose> poses_table) const;

  /// True when object i is scored by observations (false: by the pose prior).
  [[nodiscard]] bool uses_keypoints(std::size_t i) const { return objects_[i].observations > 0; }
  [[nodiscard]] std::size_t num_objects() const { return objects_.size(); }
  /// Root-mean-square reprojection error of object i in pixels over every camera (NaN without
  /// keypoints).
  [[nodiscard]] double rms_reprojection_px(std::size_t i, const Pose& pose_table) const;

  /// Whitened residuals of object i (each keypoint's dx / sigma_x, dy / sigma_y in every camera
  /// that sees it, then each depth's dz / sigma, then under PosePriorScope::All the pose term's
  /// six: the rotation vector from the nearest anchor over pose_prior_rot_rad and the
  /// translation difference over pose_prior_trans_m), multiplied by sqrt of the observation's
  /// inlier weight when `weights` is given (same length, from inlier_weights). Empty without
  /// observations; NaN entries for points behind a camera.
  [[nodiscard]] Eigen::VectorXd whitened_residuals(std::size_t i, const Pose& pose_table,
                                                   const Eigen::VectorXd* weights = nullptr) const;
  /// Per residual of whitened_residuals: the posterior probability that its observation is an
  /// inlier under the robust model (1 for every residual under the Gaussian model and for the
  /// pose term's).
  [[nodiscard]] Eigen::VectorXd inlier_weights(std::size_t i, const Pose& pose_table) const;
  [[nodiscard]] const LikelihoodOptions& options() const { return options_; }

 private:
  struct View {  ///< the points of one object that one camera sees
    std::size_t camera = 0;
    Eigen::Matrix3Xd model;  ///< object frame
    Eigen::Matrix2Xd image;  ///< matched pixels
  };
  struct DepthTerm {
    Eigen::Matrix3Xd model;
    Eigen::VectorXd depth;      ///< measured, m
    Eigen::VectorXd inv_sigma;  ///< 1 / (c0 + c2 z^2) of the measured z
    double log_norm = 0;        ///< sum of -log(sqrt(2 pi) sigma)
  };
  struct Anchor {  ///< a pose of the pose-prior mixture
    Pose pose = Pose::Identity();
    double log_weight = 0;
    /// Unit line of sight (table frame) through the anchor's centre: the depth axis of the
    /// anisotropic translation term.
    Eigen::Vector3d line_of_sight = Eigen::Vector3d::UnitZ();
  };
  struct ObjectTerm {
    std::vector<View> views;
    DepthTerm depth;
    std::size_t observations = 0;
    std::vector<Anchor> anchors;  ///< the estimate and its hypotheses
  };
  struct CameraTerm {
    Camera camera;
    Pose T_camera_table = Pose::Identity();
    double inv_2sx2 = 0.5, inv_2sy2 = 0.5;
    double inv_sx = 1, inv_sy = 1;
    double log_norm_per_point = 0;  ///< -log(2 pi sigma_x sigma_y)
    double log_outlier = 0;         ///< log(F / (width height))
  };
  [[nodiscard]] double pose_prior(const ObjectTerm& o, const Pose& pose_table) const;
  /// One anchor's pose term (without its weight): the Gaussian or the heavy-tailed mixture.
  [[nodiscard]] double anchor_term(const Anchor& anchor, const Pose& pose_table) const;
  /// The whitened translation residual from `anchor` (squared norm: across the line of sight
  /// over pose_prior_trans_m, along it over the depth sigma).
  [[nodiscard]] Eigen::Vector3d whitened_translation(const Anchor& anchor,
                                                     const Pose& pose_table) const;
  /// The anchor of `o` with the largest weighted pose-prior term at `pose_table`.
  [[nodiscard]] const Anchor& nearest_anchor(const ObjectTerm& o, const Pose& pose_table) const;
  [[nodiscard]] bool scores_pose(const ObjectTerm& o) const {
    return o.observations > 0 && options_.pose_prior_scope == PosePriorScope::All;
  }
  [[nodiscard]] double view_term(const View& v, const Pose& pose_table) const;
  [[nodiscard]] double depth_term(const DepthTerm& d, const Pose& pose_table) const;

  std::vector<CameraTerm> cameras_;
  Pose T_depth_table_ = Pose::Identity();  ///< depth camera frame from the table frame
  LikelihoodOptions options_;
  std::vector<ObjectTerm> objects_;
  bool robust_ = false;
  double log_inlier_ = 0;                  ///< log(1 - F)
  double log_outlier_depth_ = 0;           ///< log(F / depth_outlier_range_m)
  double log_norm_pose_ = 0;               ///< normalizer of the 6-d pose prior
  double depth_sigma_m_ = 0;               ///< pose prior sigma along the line of sight
  double depth_t_scale_m_ = 0;             ///< the Student-t's scale along it (dof > 0)
  bool isotropic_pose_ = true;             ///< no depth sigma of its own, no Student-t
  double log_narrow_ = 0, log_broad_ = 0;  ///< mixture: log(1 - f), log f - 6 log scale
};

}  // namespace ksmc::scene
