#pragma once
/// A renderer for tests and demos (`ksmc scene render`, docs/scene-detect.md "Renderer"): the
/// scene's boxes with their database face textures, a textured table and a backdrop, drawn into
/// every camera of the scene by casting one ray per sub-pixel against the boxes (nearest hit
/// wins, so occlusion and interpenetration are right), with Lambert shading, a little blur and
/// Gaussian pixel noise; a 16-bit depth image (millimetres, 0 = none) for the depth camera of an
/// RGB-D scene, with the scene's depth noise. Deterministic for a seed.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "scene/imaging/object_db.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

struct RenderOptions {
  std::uint64_t seed = 1;        ///< table and backdrop textures, pixel and depth noise
  int supersample = 2;           ///< rays per pixel along each axis (anti-aliasing), 1..4
  double noise_sigma = 2.0;      ///< Gaussian pixel noise, grey levels (0..255)
  double blur_sigma = 0.6;       ///< Gaussian blur, pixels (0: none)
  double table_px_per_m = 1000;  ///< table cloth texture resolution
  bool depth_noise = true;       ///< add the scene's depth noise c0 + c2 z^2 to the depth image
  [[nodiscard]] std::string validate() const;
};

/// Which database object textures each scene object: the one named by the object's class, else
/// the one named by its id, else none (drawn in a plain colour, so no keypoint matches it).
[[nodiscard]] std::vector<int> database_objects_of(const Scene& scene, const ObjectDb& db);

struct RenderedView {
  std::string camera_id;
  cv::Mat colour;  ///< 8-bit BGR, the camera's size
  cv::Mat depth;   ///< CV_16UC1 millimetres for the depth camera (0: no surface), else empty
};

struct ObjectVisibility {
  std::string id;
  int db_object = -1;     ///< index into the database, -1: untextured
  long visible_px = 0;    ///< sub-pixels of camera 0 where the object is the nearest surface
  long footprint_px = 0;  ///< sub-pixels of camera 0 where its box is hit at all
  [[nodiscard]] double fraction() const {
    return footprint_px > 0 ? static_cast<double>(visible_px) / footprint_px : 0.0;
  }
};

struct Rendering {
  std::vector<RenderedView> views;           ///< per camera of the scene
  std::vector<ObjectVisibility> visibility;  ///< per scene object, in camera 0
};

/// Renders every camera of the scene. Throws ImagingError for a scene without cameras or
/// invalid options.
[[nodiscard]] Rendering render_scene(const Scene& scene, const ObjectDb& db,
                                     const RenderOptions& options);

}  // namespace ksmc::scene
