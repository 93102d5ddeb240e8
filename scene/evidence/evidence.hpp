#pragma once
/// Evidence generation (paper, section "Evidence Generation"): the scene predicates computed from
/// oriented boxes in the table frame. Contact and intersection come from box-box queries (FCL,
/// cross-checked against an exact separating-axis test), classified with tolerances.

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene/model/box.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// What "the position of o1 is higher than the position of o2" means (docs/scene-evidence.md).
enum class HigherRule : std::uint8_t {
  /// Default: the centre of a lies above the top (highest point) of b, plus the margin. Gives the
  /// paper's Fig. 1 examples and support from the table, and no support between two boxes that
  /// stand side by side on the table (unless one is more than twice as tall as the other).
  CentreAboveTop,
  /// The centre of a lies above the centre of b, plus the margin (the literal reading).
  Centre,
};

/// What the K of a test under uncertainty bounds (EvidenceOptions::intersect_scope, tilt_scope).
enum class TestScope : std::uint8_t {
  Single,  ///< each test (a pair, an object): a true state fails it at its own rate 1 - Phi(K)
  Scene,   ///< K raised with the number of objects, so that this is the rate of the whole scene
};
/// "pair" or "object" (Single), "scene".
[[nodiscard]] std::optional<TestScope> parse_test_scope(const std::string& name);
[[nodiscard]] const char* test_scope_name(TestScope s);

struct EvidenceOptions {
  double contact_distance_m = 0.005;  ///< gap up to which two boxes touch (paper: 0.5 cm)
  double intersect_depth_m = 0.002;   ///< penetration depth beyond which boxes intersect
  /// A box axis within this angle of table z is vertical (5 deg).
  double vertical_angle_rad = 5.0 * std::numbers::pi / 180.0;
  double higher_margin_m = 0.0;  ///< higher(a,b) needs z_a > z_b + margin (see docs)
  HigherRule higher_rule = HigherRule::CentreAboveTop;  ///< what z_a and z_b are (see HigherRule)
  /// When >= 0 (issue #14; off, -1, by default: the paper's higher), higher(a, b) also needs the
  /// two boxes' footprints on the table plane to overlap by more than this (metres), so that a
  /// box that only touches the side of a lower neighbour is not above it (rule r10 would make it
  /// a support). footprint_overlap() has the measure.
  double higher_overlap_m = -1;
  /// Evidence under pose uncertainty (issue #14, docs/scene-analysis.md): when > 0 and
  /// `position_covariance` holds one matrix per object, the tolerances of a pair follow the
  /// uncertainty of its gap: with sigma the standard deviation of the two boxes' relative position
  /// along the pair's separating axis (sum of both covariances; the table has none), contact needs
  /// gap <= max(contact_distance_m, k sigma) and intersect needs depth > max(intersect_depth_m,
  /// k sigma); stable(o) accepts a tilt up to max(vertical_angle_rad, k tilt_sigma_rad[o]). A gap
  /// or a penetration the sensor cannot tell from zero is then not taken as evidence. 0: the
  /// paper's fixed tolerances. analyze_scene fills the covariances (pose_uncertainty.hpp).
  double uncertainty_k = 0;
  /// The k of the intersect tolerance alone; negative (default): the same as uncertainty_k.
  /// A smaller one keeps the penetrations of false estimates (1-2.5 cm) visible while contact
  /// and stable follow the wider tolerance.
  double intersect_uncertainty_k = -1;
  /// Under uncertainty (uncertainty_k > 0): what the intersect K holds to its one-sided rate
  /// alpha = 1 - Phi(K) (the chance that a resting box's estimate, sunk into its support by its
  /// pose error, reads as intersecting). Single (default): each pair. Scene: the whole scene of
  /// m objects (each rests on something: m such tests), by Sidak's correction: the K of a pair is
  /// Phi^-1((1 - alpha)^(1/m)) (sidak_k; 2.5 -> 3.02 at 5 objects, 3.34 at 15, 3.53 at 30), so
  /// that a 30-object scene holds a false intersect no more often than a one-object one
  /// (docs/scene-analysis.md, "Tolerances for a whole scene"). Only for a resting pair (two
  /// stable bodies; the table is one): a tilted box (a false estimate, a leaning board) is no
  /// resting contact, and its pairs keep the single test's K. compute_evidence applies it.
  TestScope intersect_scope = TestScope::Single;
  /// The same for the contact tolerance of a resting pair (a stable box lifted off its support
  /// by its pose error past K sigma hovers): Single (default) uncertainty_k for every pair,
  /// Scene sidak_k of it for two stable bodies (the table is one). Pairs with a tilted box keep
  /// the single test's K under either scope, for contact and intersect alike.
  TestScope contact_scope = TestScope::Single;
  /// The same for the tilt test of stable(o) (an upright box read as tilted past the bound
  /// loses its support edges): Single (default) each object at uncertainty_k, Scene the K of
  /// every object raised by sidak_k before tilt_test_k.
  TestScope tilt_scope = TestScope::Single;
  /// Support from rest heights (issue #14; off by default: the paper's evidence). A stable object
  /// rests on the highest of its supports (the stable bodies below it, in contact, that it is
  /// higher than), so its bottom is at that support's top, and a support's top is at the top of
  /// what it rests on plus its own height (the size of its box along its axis nearest the
  /// vertical; the table's top for the table). These rest heights follow the support tree from
  /// the table and carry no pose noise. When on, a second support b of a whose rest top lies more
  /// than contact_distance_m below the rest top of a's highest support is not in contact with a:
  /// a reaches over b without touching it (the measured poses, each a few mm off, cannot tell a
  /// 6-12 mm overhang from a touch within the K sigma tolerance; the rest heights can).
  /// Supports whose own rest height is unknown (they rest on nothing stable) are kept.
  bool rest_heights = false;
  /// Degrees of freedom of the tilt test of stable(o) under uncertainty (1 or 2). 1 (default):
  /// the tilt magnitude up to K tilt sigmas, as a 1-D gap. 2: the tilt is a 2-D quantity (the
  /// rotation about the two horizontal axes) and its magnitude is tested at the same coverage as
  /// the K sigma interval of a gap: up to sqrt(-2 ln erfc(K / sqrt 2)) sigmas (2.96 for K = 2.5),
  /// the radius of the 2-D Gaussian's region holding the 1-D interval's probability.
  int tilt_dof = 1;
  /// Per object: covariance of its position (table frame, m^2). Empty: no uncertainty.
  std::vector<Eigen::Matrix3d> position_covariance;
  /// Per object: standard deviation of its tilt (rotation about a horizontal axis), radians.
  /// Empty or shorter: no tilt uncertainty.
  std::vector<double> tilt_sigma_rad;
  [[nodiscard]] std::string validate() const;  ///< name of the bad field with reason, or empty
};

/// The kind of a contact (paper, "Evidence Generation": vertex, edge, face), for --explain.
enum class ContactKind : std::uint8_t { None, Vertex, Edge, Face };
const char* contact_kind_name(ContactKind k);

/// How a pair was classified, for --explain.
struct PairEvidence {
  std::uint32_t a = 0, b = 0;  ///< body indices: 0 = table, i + 1 = objects[i]
  double distance = 0;         ///< separation (> 0) or -penetration depth (<= 0), metres
  bool contact = false;
  bool intersect = false;
  bool contained = false;                ///< one box inside the other
  ContactKind kind = ContactKind::None;  ///< for contacts: vertex, edge or face
  bool exact = true;   ///< false when `distance` is only a lower bound (far pairs)
  std::string reason;  ///< which classification rule fired, in words
};

/// Classifies one pair of boxes (indices a, b are copied into the result). The rules, in order:
/// bounding spheres or the separating-axis gap farther than the contact distance -> nothing;
/// a positive gap -> exact distance (FCL GJK), contact when <= contact_distance_m; overlapping:
/// one box inside the other -> intersect (contained); penetration depth (exact, from the 15 SAT
/// axes) > intersect_depth_m -> intersect; else contact (touching faces have depth 0).
/// `covariance_sum`: the sum of both boxes' position covariances for uncertainty-scaled
/// tolerances (EvidenceOptions::uncertainty_k); nullptr or k = 0: the fixed tolerances. The
/// intersect K is the pair's (scene_intersect_k of one object): compute_evidence applies the
/// Scene scope.
PairEvidence classify_pair(const Box& a, const Box& b, const EvidenceOptions& options,
                           bool explain = true, const Eigen::Matrix3d* covariance_sum = nullptr);

/// Sidak's correction of a one-sided K sigma test for `tests` independent tests: the K at which
/// all of them pass with the probability one test passes at k, Phi^-1(Phi(k)^(1/tests)). k for
/// tests <= 1 or k <= 0.
[[nodiscard]] double sidak_k(double k, std::size_t tests);
/// The intersect K of a pair in a scene of `num_objects` objects: intersect_uncertainty_k (or
/// uncertainty_k when negative), through sidak_k for Scene scope.
[[nodiscard]] double scene_intersect_k(const EvidenceOptions& options, std::size_t num_objects);
/// The contact K of a resting pair (two stable bodies) in a scene of `num_objects` objects:
/// uncertainty_k, through sidak_k for Scene scope.
[[nodiscard]] double scene_contact_k(const EvidenceOptions& options, std::size_t num_objects);
/// The tilt K of an object in a scene of `num_objects` objects: tilt_test_k of uncertainty_k
/// (through sidak_k first for Scene scope) and tilt_dof.
[[nodiscard]] double scene_tilt_k(const EvidenceOptions& options, std::size_t num_objects);

/// The K of a tilt test with `dof` degrees of freedom at the coverage of a 1-D K sigma interval
/// (EvidenceOptions::tilt_dof): k for dof 1, sqrt(-2 ln erfc(k / sqrt 2)) for dof 2.
[[nodiscard]] double tilt_test_k(double k, int dof);

/// stable(o): some box axis within vertical_angle_rad of the table's z axis.
bool is_stable(const Box& box, const EvidenceOptions& options);
/// How far the footprints of a and b on the table plane (z = 0) overlap: the smallest overlap of
/// their projections onto the horizontal parts of the six box axes (exact for upright boxes,
/// whose footprints are those rectangles; an upper bound otherwise). Negative: the gap between
/// the footprints along the best separating direction of those.
[[nodiscard]] double footprint_overlap(const Box& a, const Box& b);
/// higher(a, b) by options.higher_rule and options.higher_margin_m (and higher_overlap_m).
bool is_higher(const Box& a, const Box& b, const EvidenceOptions& options);

/// The height of a stable box's rest extent: the full size of the box along its axis nearest the
/// table's z (what it adds to a stack when it stands upright).
[[nodiscard]] double rest_extent(const Box& box);

/// The bodies as boxes in the table frame: 0 = the table, i + 1 = object i with `object_poses[i]`.
std::vector<Box> scene_bodies(const Scene& scene, std::span<const Pose> object_poses);

/// The scene graph evidence of one pose hypothesis. Bodies are indexed 0 = table, i+1 = object i.
struct SceneEvidence {
  std::size_t num_bodies = 0;
  std::vector<std::uint8_t> stable;     ///< per body
  std::vector<std::uint8_t> hover;      ///< per body
  std::vector<std::uint8_t> contact;    ///< num_bodies^2, symmetric, zero diagonal
  std::vector<std::uint8_t> intersect;  ///< num_bodies^2, symmetric, zero diagonal
  std::vector<std::uint8_t> higher;     ///< num_bodies^2: higher[a*n+b] = a higher than b
  std::vector<PairEvidence> pairs;      ///< every pair a < b
  [[nodiscard]] bool at(const std::vector<std::uint8_t>& m, std::size_t a, std::size_t b) const {
    return m[a * num_bodies + b] != 0;
  }
};

/// Evidence for the given object poses (table frame, one per scene object, in order). The table
/// is stable and never hovers. `explain` fills PairEvidence::reason (off in hot loops).
SceneEvidence compute_evidence(const Scene& scene, std::span<const Pose> object_poses,
                               const EvidenceOptions& options, bool explain = false);
/// Evidence for the scene's own poses.
SceneEvidence compute_evidence(const Scene& scene, const EvidenceOptions& options,
                               bool explain = false);

}  // namespace ksmc::scene
