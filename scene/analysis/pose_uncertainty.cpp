#include "scene/analysis/pose_uncertainty.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "scene/analysis/pnp.hpp"
#include "scene/analysis/pose_delta.hpp"

namespace ksmc::scene {

using Vec6 = PoseDelta;

std::optional<Eigen::Matrix<double, 6, 6>> laplace_factor(const Likelihood& lik, std::size_t i,
                                                          const Pose& mode) {
  const Vec6 h = (Vec6() << 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5).finished();
  auto f = [&](const Vec6& x) { return lik.object_log_likelihood(i, apply_pose_delta(mode, x)); };
  Eigen::Matrix<double, 6, 6> H;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b) {
      Vec6 ea = Vec6::Zero(), eb = Vec6::Zero();
      ea(a) = h(a);
      eb(b) = h(b);
      H(a, b) = H(b, a) = (f(ea + eb) - f(ea - eb) - f(-ea + eb) + f(-ea - eb)) / (4 * h(a) * h(b));
    }
  if (!H.allFinite()) return std::nullopt;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> info(-H);
  if (info.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix<double, 6, 6> cov = info.solve(Eigen::Matrix<double, 6, 6>::Identity());
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> chol(cov);
  if (chol.info() != Eigen::Success) return std::nullopt;
  return Eigen::Matrix<double, 6, 6>(chol.matrixL());
}

std::vector<PoseUncertainty> pose_uncertainty(const Scene& scene, const Likelihood& likelihood) {
  std::vector<PoseUncertainty> out(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    PoseUncertainty& u = out[i];
    u.position_covariance = Eigen::Matrix3d::Identity() * o.proposal.trans_m * o.proposal.trans_m;
    u.tilt_sigma_rad = o.proposal.rot_rad;
    u.factor.diagonal() << o.proposal.rot_rad, o.proposal.rot_rad, o.proposal.rot_rad,
        o.proposal.trans_m, o.proposal.trans_m, o.proposal.trans_m;
    const std::optional<Pose> fit = pnp_pose(scene, likelihood, i, o.pose_table);
    if (!fit) continue;
    const auto L = laplace_factor(likelihood, i, *fit);
    if (!L) continue;
    const Eigen::Matrix<double, 6, 6> cov = *L * L->transpose();
    u.factor = *L;
    u.position_covariance = cov.bottomRightCorner<3, 3>();
    // A rotation moves the box's surface too: a point at the half diagonal r from the centre by up
    // to r sigma_rot (sigma_rot the rotation covariance's largest axis). Added isotropically, so
    // that a well-placed but slightly turned box does not dip a corner past the tolerances.
    const double rot_var = std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(
                                             cov.topLeftCorner<3, 3>(), Eigen::EigenvaluesOnly)
                                             .eigenvalues()(2));
    u.position_covariance += Eigen::Matrix3d::Identity() * o.half_extents.squaredNorm() * rot_var;
    // The tilt: the rotation vector's horizontal part (table frame), its larger axis.
    const Eigen::Matrix2d tilt = cov.topLeftCorner<2, 2>();
    u.tilt_sigma_rad = std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(tilt, Eigen::EigenvaluesOnly)
                          .eigenvalues()(1)));
    u.from_observations = true;
  }
  return out;
}

}  // namespace ksmc::scene
