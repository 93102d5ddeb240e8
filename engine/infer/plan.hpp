#pragma once
/// What a sampler samples: the components too large for exact enumeration. The others are solved
/// exactly (small ones by enumeration, featureless ones analytically) before the chains start.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/ground/ground_network.hpp"
#include "engine/infer/propagate.hpp"
#include "engine/infer/tie_groups.hpp"
#include "engine/infer/variables.hpp"

namespace ksmc::engine::infer_detail {

struct SamplingPlan {
  std::vector<std::uint32_t> atoms;        ///< atoms of sampled components, ascending
  std::vector<std::uint32_t> features;     ///< features of sampled components, ascending
  std::vector<std::uint32_t> query_atoms;  ///< sampled atoms that are query atoms (diagnosed)
  std::vector<double> exact_marginals;     ///< per atom; set for atoms not sampled
  /// Unit propagation over the hard clauses of the sampled components: every state satisfying the
  /// hard features has these values, so chains start from them and do not move those atoms.
  HardPropagation propagation;
  std::vector<std::uint32_t> movable;  ///< sampled atoms not fixed by propagation, ascending
  /// Movable atoms tied by hard two-literal clauses: they move as a group.
  TieGroups ties;
  /// Groups tied by hard or positive soft mirror pairs that are larger than the hard groups:
  /// extra Gibbs block moves (tie_groups.hpp); only those of two or more hard groups or atoms.
  TieGroups soft_ties;
  /// Pairs of soft-tied groups that share a clause (e.g. two SameBib clusters in one
  /// transitivity clause): Gibbs block moves over both at once (at most kMaxSoftPairs).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> soft_pairs;
  /// The sampling variables over `movable`: one per atom alone, per tie group, per mutex block.
  std::vector<Variable> variables;
  std::size_t exact_components = 0;
  std::size_t sampled_components = 0;
};

/// Splits the network and propagates the hard clauses of the sampled part. Throws InferenceError
/// when the evidence violates a hard formula, when a constant hard feature is false, or when an
/// exactly solved component has no state satisfying its hard features, and HardConflictError
/// when unit propagation shows that the sampled components have none.
SamplingPlan make_plan(const GroundNetwork& net, std::uint32_t exact_below_bits);

/// The sampling variables over `movable`: blocks, tie groups, single atoms, in order of first
/// atom.
std::vector<Variable> sampling_variables(const GroundNetwork& net,
                                         std::span<const std::uint32_t> movable,
                                         const TieGroups& ties);

/// "; 3 of 5 components solved exactly" style note for result messages (empty if none).
std::string plan_note(const SamplingPlan& plan);

}  // namespace ksmc::engine::infer_detail
