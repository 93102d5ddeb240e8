#pragma once
/// Levenberg-Marquardt over a pose, shared by the analysis' keypoint fits (pnp.cpp) and the
/// detector's dense refinement (scene/imaging/refine_dense.cpp): the residuals are whitened, so
/// the cost is their squared norm; the Jacobian is numeric in the pose delta of pose_delta.hpp.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "scene/analysis/pose_delta.hpp"

namespace ksmc::scene {

struct PoseFitLimits {
  int max_steps = 30;
  /// Stop after a step that lowers the cost by less than this fraction of (1 + cost).
  double relative_gain = 1e-12;
};

/// Levenberg-Marquardt on `residuals(pose)` from `start`; `lambda` is the damping, carried
/// between calls. Returns the last pose that lowered the cost (`start` when none did or the
/// residuals are not finite).
template <typename Residuals>
Pose fit_pose(const Residuals& residuals, const Pose& start, double& lambda,
              const PoseFitLimits& limits = {}) {
  Pose x = start;
  Eigen::VectorXd r = residuals(x);
  if (r.size() < 6 || !r.allFinite()) return x;
  double cost = r.squaredNorm();
  for (int it = 0; it < limits.max_steps; ++it) {
    Eigen::MatrixXd J(r.size(), 6);
    for (int a = 0; a < 6; ++a) {
      PoseDelta d = PoseDelta::Zero();
      const double h = a < 3 ? 1e-6 : 1e-7;
      d(a) = h;
      J.col(a) = (residuals(apply_pose_delta(x, d)) - r) / h;
    }
    if (!J.allFinite()) return x;
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    const PoseDelta g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = JtJ;
      A.diagonal() *= 1 + lambda;
      const PoseDelta step = -A.ldlt().solve(g);
      if (!step.allFinite()) return x;
      const Pose next = apply_pose_delta(x, step);
      const Eigen::VectorXd rn = residuals(next);
      const double cn = rn.allFinite() ? rn.squaredNorm() : HUGE_VAL;
      if (cn < cost) {
        improved = true;
        const bool converged = cost - cn < limits.relative_gain * (1 + cost);
        x = next;
        r = rn;
        cost = cn;
        lambda = std::max(1e-9, lambda / 10);
        if (converged) it = limits.max_steps;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return x;
}

}  // namespace ksmc::scene
