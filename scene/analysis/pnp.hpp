#pragma once
/// Data-driven pose candidates: the PnP fit of an object's matched keypoints (OpenCV solvePnP).

#include <optional>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// The PnP fit of object i's keypoints, as a pose in the table frame (OpenCV solvePnP, iterative
/// Levenberg-Marquardt from `guess_table`, with the scene's intrinsics and distortion). nullopt
/// with fewer than 4 keypoints (solvePnP asserts on fewer) or when the fit fails.
[[nodiscard]] std::optional<Pose> pnp_pose(const Scene& scene, std::size_t i,
                                           const Pose& guess_table);

}  // namespace ksmc::scene
