#pragma once
/// Full conditionals of one sampling variable given the rest of a state, under the whole model
/// (soft weights and hard features): used by Gibbs to move and, Rao-Blackwellized, by Gibbs and
/// MC-SAT to estimate marginals. The state is left unchanged.

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {

/// The probability of a flip that changes the satisfied soft weight by `dscore` and the violated
/// hard features by `dhard`: 0 when it violates more, 1 when fewer, else the logistic of dscore.
inline double flip_probability_of(double dscore, std::int64_t dhard) {
  if (dhard > 0) return 0.0;
  if (dhard < 0) return 1.0;
  return 1.0 / (1.0 + std::exp(-dscore));
}

/// Probability that atom x (outside any block) has the value opposite to its current one. A flip
/// that would violate more hard features than now has probability 0.
double flip_probability(WorldState& state, std::uint32_t x);

/// Probability that every atom of `group` has the value opposite to its current one (they flip
/// together), 0 when that would violate more hard features than now.
double group_flip_probability(WorldState& state, std::span<const std::uint32_t> group);

/// A Gibbs block move over two groups at once: draws which of them to flip (neither, the first,
/// the second, both) from the exact conditional, never adding a hard violation. `flip(atom)`
/// applies a flip to the state and anything kept in step with it. Returns true if it moved.
template <typename Rng, typename Flip>
bool pair_group_move(WorldState& state, std::span<const std::uint32_t> g1,
                     std::span<const std::uint32_t> g2, Rng& rng, const Flip& flip) {
  const double s0 = state.score();
  const std::uint64_t h0 = state.hard_violations();
  double w[4] = {0, 0, 0, 0};  // log weights relative to now; -inf when a hard formula breaks
  const auto eval = [&](int k) {
    w[k] = state.hard_violations() > h0 ? -1e300 : state.score() - s0;
  };
  for (std::uint32_t a : g1) state.flip(a);
  eval(1);
  for (std::uint32_t a : g2) state.flip(a);
  eval(3);
  for (std::uint32_t a : g1) state.flip(a);
  eval(2);
  for (std::uint32_t a : g2) state.flip(a);
  double mx = 0;
  for (double v : w) mx = v > mx ? v : mx;
  double p[4], total = 0;
  for (int k = 0; k < 4; ++k) total += p[k] = w[k] < -1e299 ? 0.0 : std::exp(w[k] - mx);
  double u = rng.uniform() * total;
  int pick = 0;
  for (; pick < 3 && u >= p[pick]; ++pick) u -= p[pick];
  if (p[pick] == 0) return false;
  if ((pick & 1) != 0) {
    for (std::uint32_t a : g1) flip(a);
  }
  if ((pick & 2) != 0) {
    for (std::uint32_t a : g2) flip(a);
  }
  return pick != 0;
}

/// Distribution of block b's true atom: weights[i] = P(atom i of the block is the true one),
/// and for an at-most-one block weights[k] = P(none). Choices that break a hard feature get 0.
/// Returns the index of the current choice.
std::size_t block_distribution(WorldState& state, std::uint32_t b, std::vector<double>& weights);

/// Moves block b to choice `pick` (as numbered by block_distribution).
void set_block_choice(WorldState& state, std::uint32_t b, std::size_t pick);

}  // namespace ksmc::engine::infer_detail
