#pragma once
/// A pose estimator's output in the BOP challenge format (../shared/SCENE_FORMAT.md, "BOP
/// results"; docs/scene-import-bop.md, "Results"): a CSV file `scene_id,im_id,obj_id,score,R,t,
/// time` (R 9 numbers row-major and t 3 numbers in mm, each separated by spaces). One image's
/// estimates become a scene: every estimate a box with its score (the model's bounding box, as
/// in import_bop); estimates of one obj_id whose box centres are closer than the box's smallest
/// half extent (two real instances of one model cannot be that close without interpenetrating;
/// at least 5 mm) are merged into one object: the highest-scored pose first, the others its
/// hypotheses. With the image's ground truth (scene_gt.json) the scene is labelled for `scene
/// eval`: an object none of whose poses is within the pose-error criterion of a ground-truth
/// instance of its obj_id is `false`; a ground-truth instance that no object found and that
/// supports (in the ground truth's own evidence, rule r10) a found instance makes that object
/// `hidden`; the support edges between found instances (and the table) become `support`.
///
/// The pose-error criterion is BOP's MSSD on the model's bounding box: the largest distance
/// between corresponding box corners under the two poses (the 8 corners of a box map onto
/// themselves under its 180-degree symmetries, so box symmetries are forgiven), below 0.2 of the
/// model diameter (the box diagonal when models_info has no diameter). Matching is greedy in the
/// order of the scores, one object per ground-truth instance, as in the BOP toolkit.

#include <cstdint>
#include <string>
#include <vector>

#include "scene/datasets/bop_import.hpp"

namespace ksmc::scene {

/// One row of a BOP results CSV.
struct BopEstimate {
  long long scene_id = 0, im_id = 0, obj_id = 0;
  double score = 0;
  Eigen::Matrix3d R_m2c = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_m2c_mm = Eigen::Vector3d::Zero();
  double time_s = -1;
  std::size_t line = 0;  ///< 1-based line in the file
};

/// Reads every row; throws SceneError `FILE:LINE: ...` (a header other than BOP's, a row with
/// the wrong number of fields, an R of 8 numbers, a score outside [0, 1], ...).
std::vector<BopEstimate> read_bop_results(const BopFile& csv);

struct BopResultsOptions {
  BopImportOptions import;  ///< table frame, image size, ... (image_id: the im_id to import)
  /// MSSD threshold as a fraction of the model diameter. Default 0.2.
  double mssd_fraction = 0.2;
  /// Smallest merge distance (m). Default 0.005.
  double min_merge_distance_m = 0.005;
  /// Rows with a score below this are left out. Default 0 (all).
  double min_score = 0;
};

/// Imports the estimates of image `im_id` (all of `estimates` must belong to it). `files`:
/// models_info and scene_camera as for import_bop; scene_gt when given labels the ground truth.
/// Throws SceneError.
BopImport import_bop_results(const BopFiles& files, const std::string& results_name,
                             const std::vector<BopEstimate>& estimates,
                             const BopResultsOptions& options);

}  // namespace ksmc::scene
