#pragma once
/// Evidence-aware grounding: Model + Database + query -> GroundNetwork.
/// See DESIGN.md "Semantics" and "Grounding".

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/ground/ground_network.hpp"
#include "engine/model/builder.hpp"
#include "engine/model/model.hpp"
#include "grammar/diagnostics.hpp"

namespace ksmc::engine {

struct GroundOptions {
  /// Upper bound on candidate groundings of any one formula (estimated before enumeration);
  /// past it grounding stops with an error naming the formula and the estimate.
  std::uint64_t max_ground = 200'000'000;
  /// World-assumption overrides (Alchemy's -cw/-ow). Query predicates are always open-world.
  std::vector<PredId> closed_world;
  std::vector<PredId> open_world;
  /// When false, a hard formula falsified by evidence does not add an error; the network is
  /// marked (GroundNetwork::evidence_violates_hard) instead. Used by the scene prior.
  bool hard_violation_is_error = true;
  /// Report every unknown atom of a query predicate, also those in no ground feature
  /// (their marginal is 0.5, or set by their mutex block).
  bool include_unconstrained_query_atoms = true;
};

/// Grounds `model` against `db` for the given query. Returns nullopt after adding located
/// errors to diags (hard formula violated by evidence, impossible mutex block, size bound).
std::optional<GroundNetwork> ground(const Model& model, const Database& db,
                                    const std::vector<QueryPattern>& query,
                                    const GroundOptions& options, grammar::Diagnostics& diags);

/// "pred(A,B)" for an unknown atom of the network.
std::string atom_name(const Model& model, const GroundNetwork& net, AtomId atom);

}  // namespace ksmc::engine
