#include "engine/infer/conditionals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ksmc::engine::infer_detail {

double flip_probability(WorldState& state, std::uint32_t x) {
  double ds = 0;
  std::int64_t dh = 0;
  state.flip_delta(x, ds, dh);
  return flip_probability_of(ds, dh);
}

double group_flip_probability(WorldState& state, std::span<const std::uint32_t> group) {
  const double s0 = state.score();
  const std::uint64_t h0 = state.hard_violations();
  for (std::uint32_t a : group) state.flip(a);
  const double ds = state.score() - s0;
  const std::uint64_t h1 = state.hard_violations();
  for (auto it = group.rbegin(); it != group.rend(); ++it) state.flip(*it);
  if (h1 > h0) return 0.0;
  if (h1 < h0) return 1.0;
  return 1.0 / (1.0 + std::exp(-ds));
}

std::size_t block_distribution(WorldState& state, std::uint32_t b, std::vector<double>& weights) {
  const GroundNetwork& net = state.net();
  auto atoms = net.block_atoms(b);
  const std::size_t k = atoms.size();
  const std::size_t nchoice = net.block(b).exactly_one ? k : k + 1;
  const std::uint32_t t = state.block_true(b);
  const double s0 = state.score();
  const std::uint64_t h0 = state.hard_violations();
  std::size_t current = k;
  weights.assign(nchoice, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < nchoice; ++i) {
    const std::uint32_t y = i < k ? index(atoms[i]) : kNone;
    if (y == t) {
      weights[i] = 0;
      current = i;
      continue;
    }
    if (t != kNone) state.flip(t);
    if (y != kNone) state.flip(y);
    if (state.hard_violations() <= h0) weights[i] = state.score() - s0;
    if (y != kNone) state.flip(y);
    if (t != kNone) state.flip(t);
  }
  const double mx = *std::max_element(weights.begin(), weights.end());
  double total = 0;
  for (double& w : weights) {
    w = std::exp(w - mx);
    total += w;
  }
  for (double& w : weights) w /= total;
  return current;
}

void set_block_choice(WorldState& state, std::uint32_t b, std::size_t pick) {
  const GroundNetwork& net = state.net();
  auto atoms = net.block_atoms(b);
  const std::uint32_t t = state.block_true(b);
  const std::uint32_t y = pick < atoms.size() ? index(atoms[pick]) : kNone;
  if (y == t) return;
  if (t != kNone) state.flip(t);
  if (y != kNone) state.flip(y);
}

}  // namespace ksmc::engine::infer_detail
