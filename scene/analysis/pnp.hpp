#pragma once
/// Data-driven pose candidates: the fit of an object's observations over every camera of the rig
/// and every measured depth. Starting points: the reprojection fit in each camera that sees at
/// least four keypoints (inside RANSAC under the robust likelihood, the paper's estimator), a
/// Kabsch/Umeyama fit (Eigen::umeyama) of the model points to the back-projected RGB-D points
/// when at least three have a depth (inside a RANSAC loop under the robust likelihood), and the
/// guess. Each start is refined by Levenberg-Marquardt on the likelihood's whitened residuals of
/// all observations (stereo: the reprojection error in both views; RGB-D: pixels and depths),
/// iteratively reweighted by the robust model's inlier probabilities; the start whose refined
/// pose has the highest likelihood wins.

#include <optional>

#include "scene/analysis/likelihood.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// The fit of object i's observations, as a pose in the table frame. nullopt when the object has
/// no observations or every fit fails.
[[nodiscard]] std::optional<Pose> pnp_pose(const Scene& scene, const Likelihood& likelihood,
                                           std::size_t i, const Pose& guess_table);

/// Levenberg-Marquardt refinement of `start` on object i's whitened residuals (reweighted by the
/// inlier probabilities under the robust model). Returns `start` when no step improves it.
[[nodiscard]] Pose refine_pose(const Likelihood& likelihood, std::size_t i, const Pose& start);

}  // namespace ksmc::scene
