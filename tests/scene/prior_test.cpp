#include "scene/prior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/ground/ground_network.hpp"
#include "engine/infer/inference.hpp"
#include "synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

using engine::AtomId;
using engine::Literal;

/// Brute force over all states of a small network.
double brute_force_log_partition(const engine::GroundNetwork& net) {
  const std::size_t n = net.num_atoms();
  double total = -std::numeric_limits<double>::infinity();
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << n); ++s) {
    auto value = [&](AtomId a) { return ((s >> engine::index(a)) & 1u) != 0; };
    bool ok = true;
    for (std::size_t b = 0; b < net.num_blocks() && ok; ++b) {
      int ones = 0;
      for (auto a : net.block_atoms(b)) ones += value(a);
      ok = ones == 1 || (!net.block(b).exactly_one && ones == 0);
    }
    double score = 0;
    for (std::size_t f = 0; f < net.num_features() && ok; ++f) {
      const auto& feat = net.feature(f);
      bool sat = true;
      for (auto c = feat.clause_begin; c < feat.clause_end && sat; ++c) {
        bool cs = false;
        for (auto lit : net.clause(c)) cs |= lit.holds(value(lit.atom()));
        sat = cs;
      }
      if (feat.hard && !sat) ok = false;
      if (!feat.hard && sat) score += feat.weight;
    }
    if (!ok) continue;
    const double m = std::max(total, score);
    total = m + std::log(std::exp(total - m) + std::exp(score - m));
  }
  return total + net.log_constant();
}

engine::GroundNetwork random_network(std::uint64_t seed, std::size_t atoms, std::size_t features,
                                     bool with_block) {
  std::mt19937_64 rng(seed);
  engine::GroundNetwork net;
  for (std::size_t a = 0; a < atoms; ++a)
    net.add_atom(engine::make_id<engine::PredId>(0),
                 std::vector<engine::ConstId>{engine::make_id<engine::ConstId>(a)}, true);
  std::uniform_int_distribution<std::size_t> pick(0, atoms - 1);
  std::uniform_real_distribution<double> w(0.1, 2.5);
  for (std::size_t f = 0; f < features; ++f) {
    std::vector<std::vector<Literal>> clauses(1 + f % 2);
    for (auto& c : clauses)
      for (int k = 0; k < 2; ++k)
        c.push_back(Literal::make(engine::make_id<AtomId>(pick(rng)), rng() % 2 == 0));
    net.add_feature(w(rng), f % 7 == 3, false, 0, clauses);
  }
  if (with_block) {
    std::vector<AtomId> block = {engine::make_id<AtomId>(0), engine::make_id<AtomId>(1),
                                 engine::make_id<AtomId>(2)};
    net.add_block(block, true);
  }
  net.add_log_constant(1.25);
  net.finalize();
  return net;
}

TEST(PriorElimination, MatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto net = random_network(seed, 4 + seed % 8, 6 + seed, seed % 3 == 0);
    const double want = brute_force_log_partition(net);
    const double got = log_partition_elimination(net, 1 << 20);
    if (std::isinf(want))
      EXPECT_EQ(got, want) << seed;
    else
      EXPECT_NEAR(got, want, 1e-9) << seed;
  }
}

TEST(PriorElimination, MaxMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto net = random_network(seed, 4 + seed % 8, 6 + seed, seed % 3 == 0);
    // Brute force: the best state's score.
    double best = -std::numeric_limits<double>::infinity();
    const std::size_t n = net.num_atoms();
    for (std::uint64_t st = 0; st < (std::uint64_t{1} << n); ++st) {
      auto value = [&](AtomId a) { return ((st >> engine::index(a)) & 1u) != 0; };
      bool ok = true;
      for (std::size_t b = 0; b < net.num_blocks() && ok; ++b) {
        int ones = 0;
        for (auto a : net.block_atoms(b)) ones += value(a);
        ok = ones == 1;
      }
      double score = 0;
      for (std::size_t f = 0; f < net.num_features() && ok; ++f) {
        const auto& feat = net.feature(f);
        bool sat = true;
        for (auto c = feat.clause_begin; c < feat.clause_end && sat; ++c) {
          bool cs = false;
          for (auto lit : net.clause(c)) cs |= lit.holds(value(lit.atom()));
          sat = cs;
        }
        if (feat.hard && !sat) ok = false;
        if (!feat.hard && sat) score += feat.weight;
      }
      if (ok) best = std::max(best, score);
    }
    const double got = log_max_score_elimination(net, 1 << 20);
    if (std::isinf(best))
      EXPECT_EQ(got, best) << seed;
    else
      EXPECT_NEAR(got, best + net.log_constant(), 1e-9) << seed;
  }
}

TEST(PriorElimination, MatchesExactEnumeration) {
  const auto net = random_network(99, 14, 20, true);
  EXPECT_NEAR(log_partition_elimination(net, 1 << 20), engine::log_partition_exact(net), 1e-9);
}

TEST(PriorElimination, StarBeyondTheEnumerationBoundStaysExact) {
  // One hub atom tied to 40 leaves: 41 atoms in one component, treewidth 1.
  engine::GroundNetwork net;
  const std::size_t leaves = 40;
  for (std::size_t a = 0; a <= leaves; ++a)
    net.add_atom(engine::make_id<engine::PredId>(0),
                 std::vector<engine::ConstId>{engine::make_id<engine::ConstId>(a)}, true);
  const auto hub = engine::make_id<AtomId>(0);
  for (std::size_t a = 1; a <= leaves; ++a)
    net.add_feature(1.5, false, false, 0,
                    {{Literal::make(hub, true), Literal::make(engine::make_id<AtomId>(a), false)}});
  net.finalize();
  EXPECT_THROW((void)engine::log_partition_exact(net), engine::InferenceError);
  // hub false: every clause satisfied: 2^40 e^(40*1.5); hub true: (e^1.5 + 1)^40.
  const double a = leaves * std::log(2.0) + leaves * 1.5;
  const double b = leaves * std::log(std::exp(1.5) + 1.0);
  const double want = std::max(a, b) + std::log1p(std::exp(std::min(a, b) - std::max(a, b)));
  EXPECT_NEAR(log_partition_elimination(net, 1 << 20), want, 1e-9);
  EXPECT_THROW((void)log_partition_elimination(net, 2), PriorError);
}

}  // namespace
}  // namespace ksmc::scene
