#include "engine/infer/plan.hpp"

#include <algorithm>
#include <cmath>

#include "engine/infer/exact_component.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/variables.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {

SamplingPlan make_plan(const GroundNetwork& net, std::uint32_t exact_below_bits) {
  if (net.evidence_violates_hard()) {
    throw InferenceError("the evidence violates a hard formula: " + net.hard_violation());
  }
  SamplingPlan plan;
  plan.exact_marginals.assign(net.num_atoms(), 0.0);
  WorldState state(net);
  std::vector<std::uint8_t> in_component(net.num_features(), 0);
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    auto feats = net.component_features(c);
    for (std::uint32_t f : feats) in_component[f] = 1;
    auto atoms = net.component_atoms(c);
    bool exact = false;
    if (exact_below_bits > 0) {
      exact = feats.empty() || component_log2_states(net, c) <= exact_below_bits + 1e-9;
    }
    if (exact) {
      double lz = enumerate_component(state, c, exact_below_bits, &plan.exact_marginals);
      if (std::isinf(lz)) {
        throw InferenceError("no state satisfies the hard formulas of connected component " +
                             std::to_string(c) + " (" + std::to_string(atoms.size()) + " atoms)");
      }
      ++plan.exact_components;
      continue;
    }
    ++plan.sampled_components;
    for (AtomId a : atoms) {
      plan.atoms.push_back(index(a));
      if (net.is_query(a)) plan.query_atoms.push_back(index(a));
    }
    plan.features.insert(plan.features.end(), feats.begin(), feats.end());
  }
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    if (in_component[f] == 0 && net.feature(f).hard &&
        !state.feature_satisfied(static_cast<std::uint32_t>(f))) {
      throw InferenceError("no state satisfies the hard formulas: ground feature " +
                           std::to_string(f) + " has an empty clause");
    }
  }
  std::sort(plan.atoms.begin(), plan.atoms.end());
  std::sort(plan.query_atoms.begin(), plan.query_atoms.end());
  std::sort(plan.features.begin(), plan.features.end());
  plan.propagation = propagate_hard(net, plan.features);
  if (plan.propagation.conflict()) throw conflict_error(net, plan.propagation);
  for (std::uint32_t a : plan.atoms) {
    if (plan.propagation.fixed[a] == HardPropagation::kOpen) plan.movable.push_back(a);
  }
  plan.ties = find_tie_groups(net, plan.features, plan.movable);
  plan.variables = sampling_variables(net, plan.movable, plan.ties);
  {
    // Soft-tied groups, kept only when they join more than one hard group or atom.
    TieGroups all = find_tie_groups(net, plan.features, plan.movable, true);
    TieGroups kept;
    kept.group_of.assign(net.num_atoms(), TieGroups::kNoGroup);
    kept.begin.push_back(0);
    for (std::uint32_t g = 0; g < all.size(); ++g) {
      auto members = all.group(g);
      const std::size_t hard = plan.ties.group_of_atom(members.front()).size();
      // Small clusters only: a block move over a large one (Tuffy class: papers linked by
      // citations) is costly and almost never accepted.
      constexpr std::size_t kMaxSoftCluster = 16;
      if (members.size() <= std::max<std::size_t>(1, hard) || members.size() > kMaxSoftCluster) {
        continue;
      }
      for (std::uint32_t a : members) kept.group_of[a] = static_cast<std::uint32_t>(kept.size());
      kept.members.insert(kept.members.end(), members.begin(), members.end());
      kept.begin.push_back(static_cast<std::uint32_t>(kept.members.size()));
    }
    if (kept.size() > 0) plan.soft_ties = std::move(kept);
  }
  if (plan.soft_ties.size() > 1) {
    constexpr std::size_t kMaxSoftPairs = 100000;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    std::vector<std::uint32_t> in_clause;
    for (std::uint32_t f : plan.features) {
      const GroundFeature& feat = net.feature(f);
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
        in_clause.clear();
        for (Literal l : net.clause(c)) {
          const std::uint32_t g = plan.soft_ties.group_of[index(l.atom())];
          if (g != TieGroups::kNoGroup) in_clause.push_back(g);
        }
        std::sort(in_clause.begin(), in_clause.end());
        in_clause.erase(std::unique(in_clause.begin(), in_clause.end()), in_clause.end());
        for (std::size_t i = 0; i < in_clause.size(); ++i) {
          for (std::size_t j = i + 1; j < in_clause.size(); ++j) {
            pairs.emplace_back(in_clause[i], in_clause[j]);
          }
        }
      }
      if (pairs.size() > 4 * kMaxSoftPairs) break;
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    if (pairs.size() <= kMaxSoftPairs) plan.soft_pairs = std::move(pairs);
  }
  return plan;
}

std::vector<Variable> sampling_variables(const GroundNetwork& net,
                                         std::span<const std::uint32_t> movable,
                                         const TieGroups& ties) {
  std::vector<Variable> vars;
  std::vector<std::uint8_t> block_seen(net.num_blocks(), 0);
  std::vector<std::uint8_t> group_seen(ties.size(), 0);
  for (std::uint32_t a : movable) {
    const std::uint32_t b = net.atom_block(make_id<AtomId>(a));
    if (b != GroundNetwork::kNoBlock) {
      if (block_seen[b] == 0) vars.push_back({b, true});
      block_seen[b] = 1;
      continue;
    }
    const std::uint32_t g = ties.group_of.empty() ? TieGroups::kNoGroup : ties.group_of[a];
    if (g == TieGroups::kNoGroup) {
      vars.push_back({a, false});
    } else if (group_seen[g] == 0) {
      group_seen[g] = 1;
      vars.push_back({g, false, true});
    }
  }
  return vars;
}

std::string plan_note(const SamplingPlan& plan) {
  std::string note;
  if (plan.exact_components > 0) {
    note += "; " + std::to_string(plan.exact_components) + " of " +
            std::to_string(plan.exact_components + plan.sampled_components) +
            " connected components solved exactly";
  }
  if (plan.ties.size() > 0) {
    note += "; " + std::to_string(plan.ties.members.size()) +
            " atoms tied by hard formulas move in " + std::to_string(plan.ties.size()) + " groups";
  }
  if (plan.soft_ties.size() > 0) {
    note += "; " + std::to_string(plan.soft_ties.size()) + " soft-tied clusters (" +
            std::to_string(plan.soft_pairs.size()) + " pairs) get block moves";
  }
  if (plan.propagation.fixed_count > 0) {
    note +=
        "; " + std::to_string(plan.propagation.fixed_count) + " atoms fixed by the hard formulas";
  }
  return note;
}

}  // namespace ksmc::engine::infer_detail
