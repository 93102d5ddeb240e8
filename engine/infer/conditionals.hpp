#pragma once
/// Full conditionals of one sampling variable given the rest of a state, under the whole model
/// (soft weights and hard features): used by Gibbs to move and, Rao-Blackwellized, by Gibbs and
/// MC-SAT to estimate marginals. The state is left unchanged.

#include <cstdint>
#include <span>
#include <vector>

#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {

/// Probability that atom x (outside any block) has the value opposite to its current one. A flip
/// that would violate more hard features than now has probability 0.
double flip_probability(WorldState& state, std::uint32_t x);

/// Probability that every atom of `group` has the value opposite to its current one (they flip
/// together), 0 when that would violate more hard features than now.
double group_flip_probability(WorldState& state, std::span<const std::uint32_t> group);

/// Distribution of block b's true atom: weights[i] = P(atom i of the block is the true one),
/// and for an at-most-one block weights[k] = P(none). Choices that break a hard feature get 0.
/// Returns the index of the current choice.
std::size_t block_distribution(WorldState& state, std::uint32_t b, std::vector<double>& weights);

/// Moves block b to choice `pick` (as numbered by block_distribution).
void set_block_choice(WorldState& state, std::uint32_t b, std::size_t pick);

}  // namespace ksmc::engine::infer_detail
