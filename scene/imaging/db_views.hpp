#pragma once
/// Keypoints of an object photographed from around it (docs/scene-detect.md "Object database"):
/// the paper's database (DESIRE) was made from images of each object from all sides. The box
/// stands on a textured table on each of its three axes in turn and a camera sees it from
/// several directions, elevations and distances; the renderer (render.hpp) draws each view, and
/// every SIFT keypoint of a view whose pixel's ray meets the box becomes a database point where
/// the ray enters the box. Unlike the face-texture views of make_db_object, these keypoints are
/// found at the scale, blur and foreshortening a camera sees, and along the box's edges (with
/// the neighbouring face and the table in their patch).

#include <vector>

#include "scene/imaging/object_db.hpp"

namespace ksmc::scene {

struct DbViewOptions {
  int azimuths = 8;                            ///< camera directions around the box, per ring
  std::vector<double> elevations_deg{30, 60};  ///< camera elevations above the table
  std::vector<double> distances_m{0.8};        ///< camera distances from the box centre
  double focal_px = 525;                       ///< the cameras' focal length (640 x 480 class)
  int margin_px = 12;                          ///< the view's crop around the box's projection
};

/// Adds the keypoints of rendered views of `o` (its textures, half extents) to its points,
/// faces and descriptors; at most `model.max_keypoints_per_face` per view, the strongest.
/// Untextured objects gain nothing.
void add_rendered_view_keypoints(DbObject& o, const ModelOptions& model,
                                 const DbViewOptions& views);

}  // namespace ksmc::scene
