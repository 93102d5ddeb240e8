#pragma once
// Small models on which the samplers are checked against exact enumeration, and the check.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/smokers_network.hpp"
#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine::testing {

/// Largest |sampled - exact| over all atoms.
inline double max_error(const GroundNetwork& net, const InferenceResult& r) {
  InferenceResult ex = infer_exact(net);
  double worst = 0;
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    worst = std::max(worst, std::abs(ex.marginals[a] - r.marginals[a]));
  }
  return worst;
}

inline GroundNetwork unit_network(double w) {
  GroundNetwork net;
  auto a = add_atoms(net, 1);
  soft(net, w, {{pos(a[0])}});
  net.finalize();
  return net;
}

/// Block of 4 atoms with unit features of weights 0.5, 1, 2, -; plus a pair feature coupling
/// atom 0 of the block to a free atom.
inline GroundNetwork block_network(bool exactly_one) {
  GroundNetwork net;
  auto a = add_atoms(net, 5);
  soft(net, 0.5, {{pos(a[0])}});
  soft(net, 1.0, {{pos(a[1])}});
  soft(net, 2.0, {{pos(a[2])}});
  soft(net, 1.5, {{neg(a[0]), pos(a[4])}});
  soft(net, 0.8, {{pos(a[4])}, {neg(a[3])}});
  net.add_block(std::span<const AtomId>(a.data(), 4), exactly_one);
  net.finalize();
  return net;
}

/// a0 <=> a1 hard, a1 ^ a2 soft (one feature of two clauses), a0 soft.
inline GroundNetwork equivalence_network() {
  GroundNetwork net;
  auto a = add_atoms(net, 3);
  hard(net, {{neg(a[0]), pos(a[1])}, {pos(a[0]), neg(a[1])}});
  soft(net, 1.0, {{pos(a[0])}});
  soft(net, 2.0, {{pos(a[1])}, {pos(a[2])}});
  net.finalize();
  return net;
}

/// "EXIST x p(x)" hard over 4 atoms, with "at most one" as hard pairwise clauses and soft units:
/// the LoMRF multinomial written with formulas instead of a `!` block.
inline GroundNetwork exist_exactly_one_network() {
  GroundNetwork net;
  auto a = add_atoms(net, 4);
  hard(net, {{pos(a[0]), pos(a[1]), pos(a[2]), pos(a[3])}});
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) hard(net, {{neg(a[i]), neg(a[j])}});
    soft(net, 0.4 * i, {{pos(a[i])}});
  }
  net.finalize();
  return net;
}

/// One hard clause a v b v c and nothing else: uniform over its 7 models, P(a) = 4/7. A sampler
/// that stops at the first solution found from a random start is biased here.
inline GroundNetwork hard_or_network() {
  GroundNetwork net;
  auto a = add_atoms(net, 3);
  hard(net, {{pos(a[0]), pos(a[1]), pos(a[2])}});
  net.finalize();
  return net;
}

/// A 4x4 grid with attractive pair features (w = 0.8) and a field on the first row.
inline GroundNetwork grid_network() {
  GroundNetwork net;
  auto a = add_atoms(net, 16);
  auto at = [&](int r, int c) { return a[static_cast<std::size_t>(r * 4 + c)]; };
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (c + 1 < 4)
        soft(net, 0.8, {{neg(at(r, c)), pos(at(r, c + 1))}, {pos(at(r, c)), neg(at(r, c + 1))}});
      if (r + 1 < 4)
        soft(net, 0.8, {{neg(at(r, c)), pos(at(r + 1, c))}, {pos(at(r, c)), neg(at(r + 1, c))}});
    }
    soft(net, 0.6, {{pos(at(0, r))}});
  }
  net.finalize();
  return net;
}

/// A chain with strong implications (w = 4): near-deterministic, where samplers mix slowly.
inline GroundNetwork strong_chain_network() {
  GroundNetwork net;
  auto a = add_atoms(net, 8);
  for (std::size_t i = 0; i + 1 < a.size(); ++i) soft(net, 4.0, {{neg(a[i]), pos(a[i + 1])}});
  soft(net, 1.0, {{pos(a[0])}});
  soft(net, 2.0, {{neg(a[7])}});
  net.finalize();
  return net;
}

}  // namespace ksmc::engine::testing
