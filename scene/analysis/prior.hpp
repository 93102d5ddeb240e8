#pragma once
/// The prior p(M) of a pose hypothesis (paper, "Calculation of Prior Probability"): the MLN's
/// unnormalized probability of the hypothesis' scene graph. The evidence e of the poses is
/// computed (scene/evidence/evidence.hpp), the rules are grounded against it, and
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
#include "scene/evidence/evidence.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/scene.hpp"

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

/// How the query atoms y are removed from the world's score sum_i w_i n_i(e, y)
/// (docs/scene-analysis.md, "The prior", has the measurements behind the default).
enum class PriorMode {
  /// log sum_y exp(score): the MLN's unnormalized probability of the evidence world, the issue's
  /// "log sum over completions". Measured weakness: a hard rule whose premise holds (r10: stable,
  /// in contact, higher) pins its conclusion atoms and so removes completions; a premise that
  /// fails leaves them free (up to log 2 each). On stack2 the correct stack has 64 completions,
  /// the same boxes sunk 2-5 mm into each other 1024, and the sum ranks the sunk variant 0.57
  /// above the stack although it forces a false estimate.
  Sum,
  /// max_y score: the score of the most probable world with this evidence (the paper's
  /// "probability of a possible world x", x's query atoms at their MAP values). Every violated
  /// soft rule the evidence forces costs its weight.
  Max,
  /// log sum_y exp(score) - log #{y : the hard rules hold}: the log-sum over the completions,
  /// divided by the number of completions the hard rules allow, i.e. log E[exp(score)] for y
  /// uniform over them. It reads a hard rule as a definition (a deterministic conditional of its
  /// conclusion given its premise, which leaves the premise's probability unchanged, as in a
  /// directed model) instead of a factor that makes its premise less likely. Soft rules act as in
  /// Sum. Default.
  Mean,
};

/// How the query atoms of a ground network are reduced (the building blocks of PriorMode).
enum class ReduceKind {
  Sum,        ///< log sum_y exp(score)
  Max,        ///< max_y score
  CountHard,  ///< log #{y : hard features and blocks hold} (soft weights ignored)
};

/// "sum", "max" or "mean"; nullopt otherwise.
[[nodiscard]] std::optional<PriorMode> parse_prior_mode(const std::string& name);
[[nodiscard]] std::string prior_mode_name(PriorMode m);

/// The approximation of a component that neither enumeration nor variable elimination handles.
struct PriorApproxOptions {
  /// Annealed importance sampling (Sum, CountHard): independent particles. Default 64.
  std::uint32_t particles = 64;
  /// Temperatures of the annealing path from the uniform distribution (beta = 0) to the target
  /// (beta = 1); one Gibbs sweep per particle and temperature. Default 400 (on the test
  /// components of tests/scene/analysis/prior_test.cpp the estimate is within 0.07 of the exact
  /// value).
  std::uint32_t temperatures = 400;
  /// Penalty per violated hard factor at beta = 1 on the tempered path (beta times this before);
  /// the last step applies the hard factors exactly. Default 20.
  double hard_penalty = 20;
  /// Seed of the particles (the same seed and component give the same estimate). Default 1.
  std::uint64_t seed = 1;
  [[nodiscard]] std::string validate() const;
};

struct MlnPriorOptions {
  EvidenceOptions evidence;  ///< tolerances of the scene predicates
  PriorMode mode = PriorMode::Mean;
  /// Exact enumeration bound per component: networks whose components all have at most this many
  /// unknown atoms are enumerated (2^12 states at most), the others reduced by variable
  /// elimination (still exact, and far cheaper on the table-top rules' star-shaped components:
  /// a 30-object scene takes about 2 ms instead of 1-3 s) when its largest table stays within
  /// max_elimination_entries; otherwise approximated (`approximate`, PriorApproxOptions). The
  /// exact/approximate split is thus made by the tables' cost, not by a number of atoms. Default
  /// 12 (it was the engine's 26 until issue #14).
  engine::ExactOptions exact = [] {
    engine::ExactOptions e;
    e.max_component_atoms = 12;
    return e;
  }();
  /// Bound on the number of entries of any table built by variable elimination (default 2^22).
  std::uint64_t max_elimination_entries = std::uint64_t{1} << 22;
  /// Approximate components past the elimination bound (default true); false throws PriorError.
  bool approximate = true;
  PriorApproxOptions approx;
  /// Cache entries kept (distinct scene graphs); past it the cache is cleared. Default 4096.
  std::size_t max_cache_entries = 4096;
  [[nodiscard]] std::string validate() const;
};

/// Counters of an MlnScenePrior.
struct PriorStats {
  std::uint64_t evaluations = 0;
  std::uint64_t cache_hits = 0;
  std::uint64_t groundings = 0;    ///< cache misses: networks grounded and summed
  std::uint64_t eliminations = 0;  ///< of which reduced exactly by variable elimination
  /// Of which had a component approximated (PriorApproxOptions), and the largest such component.
  std::uint64_t approximations = 0;
  std::uint32_t largest_approximated_atoms = 0;
  double max_approx_std_error = 0;  ///< largest AIS standard error seen (log units)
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

/// Exact marginal probability of every atom of the network (indexed like its atoms), by variable
/// elimination per connected component: P(v) = Z(v = 1) / Z, one elimination per atom. nullopt
/// when a table would exceed `max_entries` or the hard formulas cannot hold. Used for the final
/// marginals of components too large to enumerate (a table with 30 objects on it is a star).
[[nodiscard]] std::optional<std::vector<double>> marginals_elimination(
    const engine::GroundNetwork& net, std::uint64_t max_entries);

/// The reduction of the query atoms of a network, per connected component.
struct QueryReduction {
  double log_value = 0;  ///< includes the network's constant (CountHard: only its free atoms)
  std::uint32_t components = 0;
  std::uint32_t approximated_components = 0;
  std::uint32_t largest_approximated_atoms = 0;
  double std_error = 0;  ///< of the approximated part (AIS; 0 when exact or for Max)
};

/// Reduces every connected component exactly by variable elimination when its tables stay within
/// `max_entries`, else by the approximation (`approx`; nullptr: throws PriorError instead).
/// Max approximations are lower bounds (the best state found).
[[nodiscard]] QueryReduction reduce_query_atoms(const engine::GroundNetwork& net, ReduceKind kind,
                                                std::uint64_t max_entries,
                                                const PriorApproxOptions* approx);

}  // namespace ksmc::scene
