#pragma once
/// The prior p(M) of a pose hypothesis (paper, "Calculation of Prior Probability"): the MLN's
/// unnormalized probability of the hypothesis' scene graph. The evidence e of the poses is
/// computed (scene/evidence.hpp), the rules are grounded against it, and
///   log p(M) = log sum_y exp(sum_i w_i n_i(e, y))
/// over the completions y of the query atoms = GroundNetwork::log_constant() + the network's log
/// partition function (engine::log_partition_exact, exact per connected component). A hypothesis
/// whose evidence breaks a hard rule has prior 0 (log prior -inf). Values are cached by evidence:
/// identical scene graphs have identical priors, and the evidence changes rarely between DDMCMC
/// iterations.

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/infer/inference.hpp"
#include "scene/evidence.hpp"
#include "scene/rules.hpp"
#include "scene/scene.hpp"

namespace ksmc::scene {

class PriorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The prior of one pose hypothesis, with the scene graph evidence it was computed from.
struct PriorEvaluation {
  SceneEvidence evidence;
  double log_prior = 0;  ///< -inf when a hard rule is broken
  bool cache_hit = false;
  std::string violation;  ///< the first hard rule the evidence breaks, when log_prior is -inf
};

/// The prior behind a small interface, so the DDMCMC loop can be tested with a fake.
class ScenePrior {
 public:
  virtual ~ScenePrior() = default;
  /// Prior of the scene graph of `poses` (table frame, one per scene object).
  virtual PriorEvaluation evaluate(std::span<const Pose> poses) = 0;
};

/// How the query atoms y are removed from the world's score sum_i w_i n_i(e, y).
enum class PriorMode {
  /// log sum_y exp(score): the MLN's unnormalized probability of the evidence world (the
  /// "completions" reading). Measured weakness: worlds in which a hard rule's premise is false
  /// leave more atoms free and gain up to log 2 per atom, so a correct stack (r10 binds
  /// supportive/supported) can score below the same stack sunk into the table.
  Sum,
  /// max_y score: the score of the most probable world with this evidence (the paper's
  /// "probability of a possible world x", taking x's query atoms at their MAP values). Every
  /// violated soft rule the evidence forces costs its weight. Default.
  Max,
};

/// "sum" or "max"; nullopt otherwise.
[[nodiscard]] std::optional<PriorMode> parse_prior_mode(const std::string& name);

struct MlnPriorOptions {
  EvidenceOptions evidence;  ///< tolerances of the scene predicates
  PriorMode mode = PriorMode::Max;
  /// Exact enumeration bound per component (engine default 26 unknown atoms). Components above it
  /// are summed by variable elimination (still exact) when its largest table stays within
  /// max_elimination_entries; otherwise PriorError is thrown (an approximate prior for such
  /// scenes is not supported yet).
  engine::ExactOptions exact;
  /// Bound on the number of entries of any table built by variable elimination (default 2^22).
  std::uint64_t max_elimination_entries = std::uint64_t{1} << 22;
  /// Cache entries kept (distinct scene graphs); past it the cache is cleared. Default 4096.
  std::size_t max_cache_entries = 4096;
  [[nodiscard]] std::string validate() const;
};

/// Counters of an MlnScenePrior.
struct PriorStats {
  std::uint64_t evaluations = 0;
  std::uint64_t cache_hits = 0;
  std::uint64_t groundings = 0;    ///< cache misses: networks grounded and summed
  std::uint64_t eliminations = 0;  ///< of which summed by variable elimination
  double seconds_evidence = 0;
  double seconds_ground = 0;
  double seconds_partition = 0;
};

/// The MLN prior for one scene and rules file. Not thread-safe (it caches).
class MlnScenePrior : public ScenePrior {
 public:
  /// `model` must outlive the prior. Throws PriorError on invalid options.
  MlnScenePrior(const Scene& scene, const SceneModel& model, MlnPriorOptions options = {});

  PriorEvaluation evaluate(std::span<const Pose> poses) override;
  /// The prior of given evidence (cached).
  PriorEvaluation evaluate_evidence(const SceneEvidence& evidence);
  [[nodiscard]] const PriorStats& stats() const { return stats_; }

 private:
  struct Cached {
    double log_prior = 0;
    std::string violation;
  };
  Cached compute(const SceneEvidence& evidence);

  const Scene& scene_;
  const SceneModel& model_;
  MlnPriorOptions options_;
  std::vector<engine::QueryPattern> query_;
  std::map<std::string, Cached> cache_;
  PriorStats stats_;
};

/// A compact key of the scene graph evidence (equal keys = equal evidence), for caches.
[[nodiscard]] std::string evidence_key(const SceneEvidence& evidence);

/// log sum over the unknown atoms of exp(sum of satisfied feature weights), plus log_constant():
/// the same value as engine::log_partition_exact, computed by variable elimination (min-fill
/// order) so that large components with a tree-like structure stay exact. Throws PriorError when
/// a table would exceed `max_entries`.
[[nodiscard]] double log_partition_elimination(const engine::GroundNetwork& net,
                                               std::uint64_t max_entries);

/// max over the unknown atoms (respecting hard features and blocks) of the sum of satisfied
/// feature weights, plus log_constant(): the log unnormalized probability of the MAP world.
/// -inf when the hard features cannot be satisfied. Throws PriorError past `max_entries`.
[[nodiscard]] double log_max_score_elimination(const engine::GroundNetwork& net,
                                               std::uint64_t max_entries);

}  // namespace ksmc::scene
