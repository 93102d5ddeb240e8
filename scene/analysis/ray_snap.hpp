#pragma once
/// A data-driven move along the line of sight ("ray snap", issue #14): a monocular camera fixes
/// an object's depth worst, and a pose a few millimetres off along its ray is sunk into its
/// supporter or hovers. The move puts the object where the ray from the camera through its
/// centre meets the first support surface (the table or the top face of another box), i.e. where
/// it would rest, and lets Metropolis-Hastings decide with likelihood x prior.
///
/// It is a Metropolis-within-Gibbs update of one coordinate: the position lambda of object i
/// along its line of sight v_i (fixed for the chain: the ray from the first camera's centre
/// through the object's estimate). Everything else (its rotation, its position across v_i, the
/// other objects) stays, so the rest position lambda_rest, a function of those alone, is the
/// same before and after the move. lambda' is drawn from the independence proposal
///   q(lambda') = w N(lambda'; lambda_rest, s_snap^2) + (1 - w) N(lambda'; lambda_fit, s_fit^2),
/// lambda_fit and s_fit the object's data-driven fit and its Laplace sigma along v_i (fixed), and
/// accepted with min(1, p(x'|D) q(lambda) / (p(x|D) q(lambda'))), which leaves the posterior
/// invariant. The second component keeps q(lambda) of a current state near the fit finite, so
/// the chain can leave the fit for the rest position and come back.
///
/// The rest position: the smallest lambda (the first surface coming from the camera) at which
/// the box's lowest point is at the height of the table (z = 0) or of the top of another box
/// whose footprint then holds the object's centre, within 5 s_fit of lambda_fit. None when the
/// ray is nearly horizontal (|v_z| < 0.2) or no surface is in reach: the move then does nothing.

#include <optional>
#include <random>
#include <span>
#include <vector>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

struct RaySnapProposal {
  Pose pose;               ///< the proposed pose of the object
  double log_q_ratio = 0;  ///< log q(lambda_current) - log q(lambda')
  double rest_lambda = 0;  ///< where the ray meets the support surface (m from the eye)
};

class RaySnaps {
 public:
  /// Per object: `fits` the data-driven fit (or the estimate) and `fit_covariance` the
  /// covariance of its position (table frame, m^2; s_fit is its sigma along the line of sight,
  /// objects with s_fit 0 take no snaps). `snap_sigma_m` is s_snap, `snap_weight` w in (0, 1].
  /// Scenes without a camera take no snaps.
  RaySnaps(const Scene& scene, std::span<const Pose> fits,
           std::span<const Eigen::Matrix3d> fit_covariance, double snap_sigma_m,
           double snap_weight);

  [[nodiscard]] bool has(std::size_t i) const { return objects_[i].fit_sigma > 0; }
  /// The object's line of sight (table frame, unit, away from the camera).
  [[nodiscard]] const Eigen::Vector3d& line_of_sight(std::size_t i) const { return objects_[i].v; }
  /// lambda_rest of object i with the other objects at `poses` (object i's rotation and its
  /// position across the ray from poses[i]); nullopt when there is none in reach.
  [[nodiscard]] std::optional<double> rest_lambda(std::span<const Pose> poses, std::size_t i) const;
  /// Draws a move of object i; nullopt when it has no rest position.
  [[nodiscard]] std::optional<RaySnapProposal> propose(std::span<const Pose> poses, std::size_t i,
                                                       std::mt19937_64& rng) const;
  /// log q(lambda) of object i for a rest position lambda_rest.
  [[nodiscard]] double log_density(std::size_t i, double lambda, double lambda_rest) const;

 private:
  struct ObjectSnap {
    Eigen::Vector3d v = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    double fit_lambda = 0, fit_sigma = 0;
  };
  Eigen::Vector3d eye_ = Eigen::Vector3d::Zero();
  std::vector<ObjectSnap> objects_;
  double snap_sigma_ = 0.001, log_w_snap_ = 0, log_w_fit_ = 0;
};

}  // namespace ksmc::scene
