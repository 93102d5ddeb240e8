#pragma once
/// Procedural textures rich in SIFT features, so that the examples and tests need no downloaded
/// images: random filled and outlined shapes (rectangles, circles, ellipses, polygons), lines and
/// letters in random colours over a two-colour gradient. Deterministic for a seed (cv::RNG,
/// which gives the same numbers on every platform).

#include <cstdint>
#include <opencv2/core/mat.hpp>

namespace ksmc::scene {

/// A width x height 8-bit BGR texture: about one shape (6..24 px radius) per 700 pixels.
[[nodiscard]] cv::Mat procedural_texture(std::uint64_t seed, int width, int height);

/// A texture with few, soft features (table cloth, background): low-contrast blobs over a
/// gradient, blurred. Some SIFT keypoints, none of them in any object database.
[[nodiscard]] cv::Mat procedural_backdrop(std::uint64_t seed, int width, int height,
                                          const cv::Scalar& base);

/// A table cloth: a sharp pattern of small spots and stripes in a few colours (many SIFT
/// keypoints, so that the table plane can be fitted to stereo points; none in any database).
[[nodiscard]] cv::Mat procedural_cloth(std::uint64_t seed, int width, int height);

}  // namespace ksmc::scene
