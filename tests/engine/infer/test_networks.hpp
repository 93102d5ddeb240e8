#pragma once
// Hand-built ground networks for the inference tests, and a brute-force oracle that enumerates
// all 2^n assignments directly (independent of the Gray-code enumeration it checks).

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/ground/ground_network.hpp"

namespace ksmc::engine::testing {

/// Literal shorthand: pos(a) / neg(a).
inline Literal pos(AtomId a) { return Literal::make(a, false); }
inline Literal neg(AtomId a) { return Literal::make(a, true); }

/// Adds n query atoms of predicate 0 with argument i.
inline std::vector<AtomId> add_atoms(GroundNetwork& net, std::size_t n) {
  std::vector<AtomId> atoms;
  for (std::size_t i = 0; i < n; ++i) {
    ConstId arg = make_id<ConstId>(net.num_atoms());
    atoms.push_back(net.add_atom(make_id<PredId>(0), std::span<const ConstId>(&arg, 1), true));
  }
  return atoms;
}

inline void soft(GroundNetwork& net, double w, std::vector<std::vector<Literal>> clauses) {
  net.add_feature(w, false, false, 0, clauses);
}
inline void hard(GroundNetwork& net, std::vector<std::vector<Literal>> clauses) {
  net.add_feature(0, true, false, 0, clauses);
}

struct BruteForce {
  std::vector<double> marginals;
  double log_z = -std::numeric_limits<double>::infinity();
  double best_cost = std::numeric_limits<double>::infinity();  ///< min soft cost, hard kept
};

/// Enumerates every assignment of the network's atoms (n <= 20), skipping states that break a
/// block or a hard feature.
inline BruteForce brute_force(const GroundNetwork& net) {
  const std::size_t n = net.num_atoms();
  BruteForce out;
  out.marginals.assign(n, 0.0);
  std::vector<double> logw;
  std::vector<std::uint32_t> states;
  double total_soft = 0;
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    if (!net.feature(f).hard) total_soft += net.feature(f).weight;
  }
  for (std::uint32_t s = 0; s < (1u << n); ++s) {
    auto val = [&](AtomId a) { return ((s >> index(a)) & 1u) != 0; };
    bool ok = true;
    for (std::size_t b = 0; b < net.num_blocks() && ok; ++b) {
      int count = 0;
      for (AtomId a : net.block_atoms(b)) count += val(a) ? 1 : 0;
      ok = net.block(b).exactly_one ? count == 1 : count <= 1;
    }
    double score = 0;
    for (std::size_t f = 0; f < net.num_features() && ok; ++f) {
      const GroundFeature& feat = net.feature(f);
      bool sat = true;
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end && sat; ++c) {
        bool any = false;
        for (Literal l : net.clause(c)) any = any || l.holds(val(l.atom()));
        sat = any;
      }
      if (feat.hard && !sat) ok = false;
      if (!feat.hard && sat) score += feat.weight;
    }
    if (!ok) continue;
    logw.push_back(score);
    states.push_back(s);
    out.best_cost = std::min(out.best_cost, total_soft - score);
  }
  if (logw.empty()) return out;
  double mx = *std::max_element(logw.begin(), logw.end());
  double z = 0;
  for (std::size_t i = 0; i < logw.size(); ++i) {
    double w = std::exp(logw[i] - mx);
    z += w;
    for (std::size_t a = 0; a < n; ++a) {
      if ((states[i] >> a) & 1u) out.marginals[a] += w;
    }
  }
  for (double& m : out.marginals) m /= z;
  out.log_z = mx + std::log(z) + net.log_constant();
  return out;
}

/// A random network: n atoms, m soft features of 1-2 clauses of 1-3 literals with weights in
/// [0, 2.5], `nhard` hard clauses of 2-3 literals, and optionally a mutex block over the first
/// `block` atoms. Finalized.
inline GroundNetwork random_network(std::uint64_t seed, std::size_t n, std::size_t m,
                                    std::size_t nhard, std::size_t block, bool exactly_one) {
  std::mt19937_64 gen(seed);
  auto uni = [&](std::size_t k) { return static_cast<std::size_t>(gen() % k); };
  GroundNetwork net;
  auto atoms = add_atoms(net, n);
  auto lit = [&]() { return Literal::make(atoms[uni(n)], uni(2) == 1); };
  for (std::size_t i = 0; i < m; ++i) {
    std::vector<std::vector<Literal>> clauses(1 + uni(2));
    for (auto& c : clauses) {
      std::size_t len = 1 + uni(3);
      for (std::size_t j = 0; j < len; ++j) c.push_back(lit());
    }
    soft(net, 2.5 * static_cast<double>(gen() % 1000) / 1000.0, clauses);
  }
  for (std::size_t i = 0; i < nhard; ++i) {
    std::vector<Literal> c;
    std::size_t len = 2 + uni(2);
    for (std::size_t j = 0; j < len; ++j) c.push_back(lit());
    hard(net, {c});
  }
  if (block > 0) {
    net.add_block(std::span<const AtomId>(atoms.data(), block), exactly_one);
  }
  net.finalize();
  return net;
}

}  // namespace ksmc::engine::testing
