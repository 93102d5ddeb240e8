#pragma once
/// Evidence under pose uncertainty as probabilities (issue #14, item 2; docs/scene-analysis.md,
/// "Soft evidence"): instead of deciding contact and intersection once, at the best poses, with
/// tolerances widened by K standard deviations, each object's pose is drawn from its posterior
/// (a Gaussian around the chain's best pose with the Laplace covariance of its likelihood,
/// pose_uncertainty.hpp), the scene predicates are computed for every draw with the fixed
/// tolerances, and the query marginals are the average of the marginals of the draws' scene
/// graphs (Jeffrey's rule: P(q) = sum_e P(e) P(q | e)), optionally weighted by the MLN prior of
/// each scene graph (importance weights of the posterior, p(e) x prior(e)). So a pair that is in
/// contact in 70 % of the draws and intersects in 30 % gives P(contact) = 0.7, P(intersect) =
/// 0.3, and every query atom the mixture of both; a support edge is drawn when its probability
/// exceeds one half. The draws keep stable, hover, higher, contact and intersect consistent with
/// each other (one geometry a draw), which independent per-pair probabilities would not.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene/analysis/marginals.hpp"
#include "scene/analysis/prior.hpp"
#include "scene/analysis/scene_graph.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// How the draws' scene graphs are weighted.
enum class SoftWeights : std::uint8_t {
  Frequency,  ///< each draw counts once (Jeffrey's rule over the pose posterior)
  Prior,      ///< each draw counts with the MLN prior of its scene graph (p(e) x prior(e))
};
[[nodiscard]] std::optional<SoftWeights> parse_soft_weights(const std::string& name);
[[nodiscard]] const char* soft_weights_name(SoftWeights w);

struct SoftEvidenceOptions {
  /// Pose draws; 0 (library default): off, the evidence of the best state decides (thresholds).
  std::uint32_t samples = 0;
  std::uint64_t seed = 1;  ///< of the draws (the same seed and inputs give the same result)
  SoftWeights weights = SoftWeights::Frequency;
  /// Factor on every object's standard deviations (1: the Laplace covariance as it is).
  double scale = 1.0;
  /// Tolerances of each draw's evidence: false (default) the fixed ones (contact_distance_m,
  /// intersect_depth_m); true the uncertainty-scaled ones of EvidenceOptions::uncertainty_k
  /// (the draws then only smooth the boundaries of the K-sigma thresholds).
  bool scaled_tolerances = false;
  [[nodiscard]] std::string validate() const;
};

/// Cholesky factor L (cov = L L^T) of one object's pose posterior, in the parameters of
/// apply_pose_delta (rotation vector about the centre, translation; table frame).
using PoseFactor = Eigen::Matrix<double, 6, 6>;

/// One pair's probabilities over the draws (weighted as the marginals are).
struct PairProbability {
  std::uint32_t a = 0, b = 0;  ///< bodies, a < b (0 = the table)
  double contact = 0, intersect = 0;
  double a_supports_b = 0, b_supports_a = 0;  ///< rule r10's support, either way
};

struct SoftSceneResult {
  SceneMarginals marginals;            ///< the weighted average over the draws
  std::vector<PairProbability> pairs;  ///< pairs with a non-zero probability of any relation
  std::uint32_t draws = 0;             ///< draws used (whose scene graph breaks no hard rule)
  std::uint32_t rejected = 0;          ///< draws whose scene graph breaks a hard rule
  std::uint32_t distinct = 0;          ///< distinct scene graphs among the used draws
  bool deadline_hit = false;           ///< stopped early by the deadline
  double seconds = 0;
};

/// Draws `options.samples` pose sets around `centre` (one factor per object), computes each
/// draw's evidence with `evidence` (its fixed tolerances unless options.scaled_tolerances) and
/// averages the marginals (`marginal_options`). `prior` gives the weights of SoftWeights::Prior
/// (its cache is shared). Stops drawing at `deadline` (at least one draw is made). Throws
/// PriorError when no draw's scene graph satisfies the hard rules.
SoftSceneResult soft_scene_marginals(
    const Scene& scene, const SceneModel& model, std::span<const Pose> centre,
    std::span<const PoseFactor> factors, const EvidenceOptions& evidence, MlnScenePrior& prior,
    const SoftEvidenceOptions& options, const MarginalOptions& marginal_options,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

/// The scene graph of `best` with the soft result: nodes and their decisions from the averaged
/// marginals, support edges where their probability exceeds 1/2, contact and intersect edges
/// where theirs does (and no support edge joins the pair).
[[nodiscard]] SceneGraph build_soft_scene_graph(const Scene& scene, const SceneEvidence& best,
                                                const SoftSceneResult& soft);

}  // namespace ksmc::scene
