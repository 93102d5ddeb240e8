#pragma once
/// The uncertainty of each object's pose given its observations, for the evidence under pose
/// uncertainty (EvidenceOptions::uncertainty_k): the Laplace approximation of the object's
/// likelihood at its data-driven fit (pnp.hpp), i.e. the inverse of minus the Hessian of
/// log p(D|pose). A monocular camera with few keypoints leaves the position along the line of
/// sight uncertain by centimetres (docs/scene-analysis.md); this is where that number comes from.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "scene/analysis/likelihood.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// Cholesky factor L (cov = L L^T) of the Laplace approximation of object i's likelihood at
/// `mode`, in the parameters x = (rotation vector, translation) of a pose moved by
/// exp(x_rot) about its centre (table frame) and translated by x_trans. Central differences.
/// nullopt when the Hessian is not negative definite (too few observations).
[[nodiscard]] std::optional<Eigen::Matrix<double, 6, 6>> laplace_factor(const Likelihood& lik,
                                                                        std::size_t i,
                                                                        const Pose& mode);

struct PoseUncertainty {
  /// Table frame, m^2: the Laplace translation block plus (half diagonal x rotation sigma)^2 I,
  /// the surface's displacement by the rotation uncertainty.
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  double tilt_sigma_rad = 0;       ///< std. dev. of the rotation about the worst horizontal axis
  bool from_observations = false;  ///< Laplace fit (else the object's proposal_sigma)
  /// Cholesky factor of the whole 6 x 6 covariance (laplace_factor; without a fit the diagonal of
  /// proposal_sigma), for drawing poses (soft_evidence.hpp).
  Eigen::Matrix<double, 6, 6> factor = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Per object: the Laplace covariance at its data-driven fit; objects without a fit (no or too
/// few observations) get the isotropic proposal_sigma of the scene file.
[[nodiscard]] std::vector<PoseUncertainty> pose_uncertainty(const Scene& scene,
                                                            const Likelihood& likelihood);

}  // namespace ksmc::scene
