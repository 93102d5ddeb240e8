#pragma once
/// BOP import (../shared/SCENE_FORMAT.md, "BOP import"; docs/scene-import-bop.md): one image of a
/// BOP scene (`scene_gt.json`, `scene_camera.json`, `models_info.json`, optionally
/// `scene_gt_info.json` and the dataset's `camera.json`) as a scene: every ground-truth instance
/// becomes a box (the model's bounding box, mm -> m), the table frame comes from
/// `cam_R_w2c`/`cam_t_w2c`, from the lowest object, or from the caller. Errors are SceneError
/// with the file and the JSON path: `scene_gt.json: 12[0].cam_R_m2c: expected 9 numbers, got 8`.

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// Where the table frame comes from.
enum class BopTableSource : std::uint8_t {
  /// `cam_R_w2c`/`cam_t_w2c` of the image: the world frame is the table frame (world z up, the
  /// table surface at world z = 0). An error when the image has none.
  WorldFrame,
  /// The table plane under the lowest object: its normal is world z when the image has
  /// `cam_R_w2c`, else the box axis most objects share (pointing towards the camera); the plane
  /// touches the lowest box bottom; the origin is the centre of the objects' footprint.
  Lowest,
  /// `BopImportOptions::T_sensor_table`.
  Given,
};

struct BopImportOptions {
  /// The image: a key of scene_gt.json ("12"; "000012" matches "12"). Empty: the file's only
  /// image (an error when it has several).
  std::string image_id;
  BopTableSource table = BopTableSource::WorldFrame;  ///< see BopTableSource
  Pose T_sensor_table = Pose::Identity();             ///< metres; used with BopTableSource::Given
  /// The table box reaches this far beyond the objects' footprint on every side (m).
  double table_margin_m = 0.1;
  double table_half_thickness_m = 0.02;  ///< half extent z of the table box (m)
  /// Instances whose visib_fract (scene_gt_info.json) is below this are left out; 0 keeps all.
  double min_visib_fract = 0.0;
  /// Leave out instances whose model cannot be a box (not in models_info.json, or no size) with
  /// a warning, instead of failing.
  bool skip_unboxable = false;
  /// Box half extents below this (flat models, size 0) are raised to it, with a warning (m).
  double min_half_extent_m = 0.0005;
  /// Image size when neither scene_camera.json (`cam_model`) nor camera.json gives it; 0 = none.
  int width = 0, height = 0;
  /// BopTableSource::Lowest without cam_R_w2c: a box axis within this angle of the estimated
  /// normal counts as aligned with it (rad).
  double normal_tolerance_rad = 10.0 * std::numbers::pi / 180.0;
  /// A box lower than this below the table plane, or a lowest box this far above it, gives a
  /// warning (m).
  double plane_warning_m = 0.005;
  /// Returns the name of the first invalid field with a reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// One BOP file: the name used in messages (and in the provenance) and its text. An empty name
/// means the file is not given.
struct BopFile {
  std::string name;
  std::string text;
  [[nodiscard]] bool given() const { return !name.empty(); }
};

struct BopFiles {
  BopFile scene_gt;       ///< required
  BopFile models_info;    ///< required
  BopFile scene_camera;   ///< optional: no camera in the scene without it (or camera.json)
  BopFile scene_gt_info;  ///< optional: visibility
  BopFile camera;         ///< optional: the dataset's camera.json (width, height; K fallback)
};

struct BopImport {
  Scene scene;                        ///< ids are the ground-truth instance indices
  std::string image_id;               ///< the key used
  std::size_t instances = 0;          ///< ground-truth instances of the image
  std::vector<std::string> warnings;  ///< what the user should know (skipped objects, ...)
  std::string table_source;           ///< how the table frame was found, in words
  /// import_bop_results with ground truth: what the labels are, in words (else empty).
  std::string labels_summary;
};

/// Imports one image. Throws SceneError (file and JSON path) on bad input or bad options.
BopImport import_bop(const BopFiles& files, const BopImportOptions& options);

/// Reads a file into a BopFile (empty path: not given). Throws SceneError when unreadable.
BopFile read_bop_file(const std::string& path);

}  // namespace ksmc::scene
