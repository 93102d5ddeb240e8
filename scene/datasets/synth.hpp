#pragma once
/// Synthetic labelled table-top scenes (issue #7, `ksmc scene synth`): boxes of varied sizes
/// standing on the table, stacks of two or three, boards leaning on a box and the table; hidden
/// objects made by removing a supporter from the observed set (what rested on it hovers); false
/// estimates injected as tilted poses that penetrate an object or the table; pose noise on the
/// observed poses; keypoints on the camera-facing, unoccluded faces projected with the true pose
/// plus pixel noise and optional outliers. The ground truth is checked against the evidence of
/// the true poses (scene/evidence/evidence.hpp) and a layout whose evidence does not match the
/// intended labels is resampled. Labelling rules: docs/scene-eval.md.
///
/// Reproducibility: scene `index` of set `seed` is a function of (seed, index, options) only.
/// Separate random streams drive the layout, the keypoints, the pixel noise, the pose noise and
/// the outliers, so changing a noise level keeps the layout and the keypoint positions (the
/// noise sweep of `scene eval` relies on it).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/datasets/synth_random.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/box.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

class SynthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The sensor a synthetic scene is observed with (issue #13): one camera; a stereo pair (a right
/// camera at +baseline along the left camera's x axis, same intrinsics); or an RGB-D camera (a
/// measured depth for every keypoint, noise c0 + c2 z^2).
enum class SynthSensor : std::uint8_t { Mono, Stereo, Rgbd };
[[nodiscard]] const char* synth_sensor_name(SynthSensor s);

struct SynthOptions {
  // --- composition (probabilities per scene unless said otherwise)
  int min_base = 2;  ///< boxes standing on the table, at least (default 2)
  /// At most (default 5, up to 40). Above 8 the table area grows with sqrt(max_base / 8) and the
  /// camera moves back by the same factor, so that the columns fit and stay in view.
  int max_base = 5;
  double stack_probability = 0.4;   ///< a base box carries a second box (default 0.4, per box)
  double stack3_probability = 0.3;  ///< a stacked box carries a third (default 0.3, per stack)
  double lean_probability = 0.35;   ///< a board leans on a free base box and the table (0.35)
  /// A supporter in a stack is removed from the observed set: the box on it hovers and has a
  /// hidden object under it (default 0.4; needs a stack, else the scene has no hidden object).
  double hidden_probability = 0.4;
  double false_probability = 0.3;  ///< a false estimate is injected (default 0.3)
  /// The false estimate sinks into the table instead of piercing an object (default 0.25).
  double false_on_table_probability = 0.25;

  // --- harder scenes (issue #14). The defaults add nothing and draw no random numbers, so the
  // default scenes are the same as before these options.
  /// A base box carries a tower: 4 to 6 boxes in all, each smaller than the one below (per box,
  /// default 0; decided before stack_probability).
  double tower_probability = 0.0;
  /// A new column's base box stands beside the base of an earlier column, face to face and 0-1 mm
  /// apart, of a similar height (contact without support; per column, default 0).
  double touch_probability = 0.0;
  /// Two boards lean on each other, their lower edges on the table (an A-frame; per scene, 0).
  double aframe_probability = 0.0;
  /// A board leans against the side face of a lone box, its upper edge 0-1 mm from the face and
  /// below the box's top (per scene, default 0; lean_probability props a board on a top edge).
  double prop_probability = 0.0;
  /// The supporter removed for a hidden object may carry a stack of two or more: the box over
  /// the gap then touches the box it carries, so it is hidden without hovering (default false:
  /// only a supporter of a top box is removed; rule r13 cannot find the other case).
  bool hidden_under_stack = false;
  /// Observed objects per scene, inclusive (0: any); layouts outside are redrawn. Sets of 15 or
  /// 30 objects use it with the composition options.
  int min_objects = 0;
  int max_objects = 0;

  // --- measurement
  /// Pose noise on the observed poses: std. dev. per axis of the rotation vector, degrees
  /// (default 1), and of the translation, millimetres (default 2). The keypoints keep the true
  /// pose.
  double pose_noise_deg = 1.0;
  double pose_noise_mm = 2.0;
  double keypoint_noise_px = 0.5;  ///< Gaussian pixel noise per axis on the keypoints (0.5 px)
  /// Fraction of each object's keypoints replaced by outliers: the true projection moved by a
  /// random offset of outlier_min_px..outlier_max_px in a random direction (default 0).
  double outlier_fraction = 0.0;
  double outlier_min_px = 10.0;  ///< smallest outlier offset (default 10 px)
  double outlier_max_px = 40.0;  ///< largest outlier offset (default 40 px)
  int keypoints_per_face = 34;   ///< points sampled per camera-facing face before occlusion (34)
  /// At most this many keypoints an object, a random subset of the visible ones (0: all; the
  /// paper's camera trial uses 14).
  int keypoints_per_object = 0;
  /// The pinhole camera (no distortion, principal point at the image centre): image size in
  /// pixels and focal length in pixels. Defaults 1280 x 960, f = 1050 px: the camera of the
  /// example scenes (scripts/make_example_scenes.py); 640 x 480, f = 525 px has the same field of
  /// view at half the resolution (docs/scene-eval.md compares them).
  int image_width = 1280;
  int image_height = 960;
  double focal_px = 1050.0;
  /// Every observed object keeps at least this many visible keypoints, else the layout is
  /// resampled (default 8; PnP needs 4).
  int min_keypoints = 8;
  double keypoint_sigma_px = 1.0;   ///< written as camera.keypoint_sigma_px (paper: 1 px)
  double proposal_rot_rad = 0.02;   ///< written as each object's proposal_sigma.rot_rad (0.02)
  double proposal_trans_m = 0.005;  ///< written as proposal_sigma.trans_m (5 mm)

  // --- sensor (issue #13; written as a version-2 scene when not mono)
  SynthSensor sensor = SynthSensor::Mono;
  /// Stereo: the right camera sees the model points of the left camera's keypoints that face it,
  /// are not occluded from it and fall into its image; same pixel noise and outlier fraction,
  /// drawn from their own streams.
  double baseline_m = 0.12;
  /// RGB-D: every keypoint has a measured depth along the camera's axis with N(0, (c0 + c2 z^2)^2)
  /// noise (Kinect class: c2 = 1.4e-3 per m); with outliers, round(outlier_fraction n) depths
  /// (their own random choice) are moved by 2..20 cm, like a depth read at a wrong pixel.
  double depth_c0 = 0.0005;
  double depth_c2 = 0.0014;

  /// Layouts tried per scene before giving up with SynthError (default 1000).
  int max_attempts = 1000;
  /// Tolerances the labels are checked with (defaults: those of `scene evidence`).
  EvidenceOptions evidence;

  /// Returns the name of the first invalid field with a reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// What an object of a synthetic scene is (kept in the provenance, for explanations).
enum class SynthRole : std::uint8_t {
  Base,     ///< stands on the table
  Stacked,  ///< rests on another box
  Board,    ///< leans on a box and the table (tilted)
  Hover,    ///< rested on a box that was removed: hovers, has a hidden object under it
  False,    ///< an injected false estimate (tilted, penetrates an object or the table)
};
[[nodiscard]] const char* synth_role_name(SynthRole r);

struct SynthScene {
  Scene scene;                   ///< observed poses, keypoints, ground_truth, provenance
  std::vector<Pose> true_poses;  ///< per scene.objects, table frame (false estimates: injected)
  std::vector<SynthRole> roles;  ///< per scene.objects
  /// Per scene.objects: the id of the body it rests or leans on ("T" for the table, empty for a
  /// false estimate); for a false estimate the id of the body it penetrates.
  std::vector<std::string> rests_on;
  std::vector<SceneObject> removed;  ///< the hidden supporters, at their true poses
  int attempts = 0;                  ///< layouts tried
};

/// Generates scene `index` of the set `seed`. Throws std::invalid_argument for invalid options
/// and SynthError when no layout matched its labels within max_attempts.
SynthScene synth_scene(const SynthOptions& options, std::uint64_t seed, std::size_t index);

/// The options, seed and index recorded in a synthetic scene's provenance (Scene::provenance_json
/// of a scene written by synth_scene), so that the scene can be regenerated with other noise
/// levels. Throws SynthError when the provenance is not that of synth_scene.
struct SynthOrigin {
  SynthOptions options;
  std::uint64_t seed = 0;
  std::size_t index = 0;
};
SynthOrigin synth_origin(const std::string& provenance_json);

/// The provenance written with a synthetic scene: generator, seed, index, attempts, every
/// option, and per object its role, what it rests on and its true pose; the removed supporters.
std::string synth_provenance_json(const SynthScene& scene, const SynthOptions& options,
                                  std::uint64_t seed, std::size_t index);

// --- internal pieces, exposed for the tests (scene/datasets/synth_keypoints.cpp)
// -----------------------

/// True when the segment from `from` to `to` (stopping 0.1 mm before `to`) passes through `box`
/// (slab test in the box frame).
[[nodiscard]] bool segment_hits_box(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                    const Box& box);

/// Keypoints of one box seen from `eye` (table frame): `per_face` random points on each face whose
/// outward normal points towards the eye, kept when no box of `occluders` lies between the eye
/// and the point and the point projects into the image. `image` holds the exact projections (no
/// noise).
Keypoints visible_keypoints(const Scene& scene, const Eigen::Vector3d& eye, const Box& box,
                            const std::vector<Box>& occluders, int per_face, SynthRng& rng);

/// Adds N(0, noise_px^2) per axis to every image point, then replaces round(outlier_fraction * n)
/// of them, chosen by a random permutation, by the exact projection moved by outlier_min_px ..
/// outlier_max_px in a random direction (mirrored when it leaves the image). The draws do not
/// depend on the levels: a larger fraction replaces a superset, a larger noise scales the same
/// draws.
void perturb_keypoints(Keypoints& keypoints, const Camera& camera, const SynthOptions& options,
                       SynthRng& noise_rng, SynthRng& outlier_rng);

/// The rig of options.sensor added to a scene whose `camera` is set: stereo gives cameras "left"
/// and "right", RGB-D camera "rgbd" with its `depth` section; mono leaves the scene as it is.
void add_synth_rig(Scene& scene, const SynthOptions& options);

/// The observations of the other cameras and of the depth sensor for one object whose
/// `keypoints` (model, exact camera-0 image) are set: exact projections into every other camera
/// of the rig (NaN where the point faces away, is occluded by `occluders` from that camera or
/// leaves its image) and exact depths along the depth camera's axis. `box` is the object's true
/// box.
void add_rig_views(const Scene& scene, const Box& box, const std::vector<Box>& occluders,
                   Keypoints& keypoints);

/// Noise and outliers on the observations add_rig_views made: the other views as
/// perturb_keypoints does the image (own streams), the depths N(0, sigma(z)^2) and the outliers'
/// depths moved by 2..20 cm. The draws do not depend on the levels.
void perturb_rig_views(Keypoints& keypoints, const Scene& scene, const SynthOptions& options,
                       SynthRng& noise_rng, SynthRng& outlier_rng);

}  // namespace ksmc::scene
