#include "scene/analysis/prior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/ground/ground_network.hpp"
#include "engine/infer/inference.hpp"
#include "tests/scene/synthetic_scene.hpp"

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

// The final marginals of large components (issue #14): one elimination per atom, against
// enumeration.
TEST(PriorElimination, MarginalsMatchExactEnumeration) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto net = random_network(seed + 40, 6 + seed, 10 + 2 * seed, seed % 2 == 0);
    const auto got = marginals_elimination(net, 1 << 20);
    engine::InferenceResult want;
    try {
      want = engine::infer_exact(net, engine::ExactOptions{});
    } catch (const engine::InferenceError&) {
      EXPECT_FALSE(got.has_value()) << seed;  // the hard features cannot hold
      continue;
    }
    ASSERT_TRUE(got.has_value()) << seed;
    ASSERT_EQ(got->size(), net.num_atoms());
    for (std::size_t a = 0; a < net.num_atoms(); ++a)
      EXPECT_NEAR((*got)[a], want.marginals[a], 1e-9) << "seed " << seed << " atom " << a;
  }
  EXPECT_FALSE(marginals_elimination(random_network(3, 12, 30, false), 2).has_value());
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
  EXPECT_NO_THROW((void)log_partition_elimination(net, 4));  // leaves first: scopes of 2 atoms
  EXPECT_THROW((void)log_partition_elimination(net, 2), PriorError);
}

// --- the approximation past the elimination bound (scene/analysis/prior_approx.cpp) ---

TEST(PriorApproximation, MatchesExactOnComponentsSmallEnoughForBoth) {
  // A bound of 16 entries admits every feature (at most 4 atoms) but not the elimination, so
  // each multi-atom component is approximated; elimination with a large bound is exact.
  PriorApproxOptions approx;
  int approximated = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto net = random_network(100 + seed, 12 + seed % 5, 16 + seed, seed % 3 == 0);
    for (ReduceKind kind : {ReduceKind::Sum, ReduceKind::CountHard, ReduceKind::Max}) {
      const QueryReduction exact = reduce_query_atoms(net, kind, 1 << 20, nullptr);
      ASSERT_EQ(exact.approximated_components, 0u);
      const QueryReduction a = reduce_query_atoms(net, kind, 16, &approx);
      approximated += a.approximated_components;
      if (std::isinf(exact.log_value)) {
        EXPECT_EQ(a.log_value, exact.log_value) << seed;
        continue;
      }
      // Measured: AIS within 0.07 of the exact value (standard errors 0.015-0.06); the annealed
      // search finds the maximum on every seed.
      const double tol = kind == ReduceKind::Max ? 1e-9 : 0.1;
      EXPECT_NEAR(a.log_value, exact.log_value, tol) << seed << " kind " << int(kind);
      if (kind != ReduceKind::Max) EXPECT_LT(a.std_error, 0.1) << seed;
    }
  }
  EXPECT_GT(approximated, 6);
}

TEST(PriorApproximation, ReproducibleAndOffByOption) {
  const auto net = random_network(7, 16, 24, false);
  PriorApproxOptions approx;
  const auto a = reduce_query_atoms(net, ReduceKind::Sum, 16, &approx);
  const auto b = reduce_query_atoms(net, ReduceKind::Sum, 16, &approx);
  EXPECT_GT(a.approximated_components, 0u);
  EXPECT_EQ(a.log_value, b.log_value);
  EXPECT_THROW((void)reduce_query_atoms(net, ReduceKind::Sum, 16, nullptr), PriorError);
  approx.particles = 1;
  EXPECT_FALSE(approx.validate().empty());
}

TEST(PriorApproximation, GridBeyondTheEnumerationBound) {
  // A 6 x 6 grid of atoms with pairwise soft features and a few hard ones: 36 atoms in one
  // component (beyond enumeration), treewidth 6 (exact by elimination with a large bound,
  // approximated with a bound of 16 entries).
  engine::GroundNetwork net;
  const std::size_t side = 6;
  for (std::size_t a = 0; a < side * side; ++a)
    net.add_atom(engine::make_id<engine::PredId>(0),
                 std::vector<engine::ConstId>{engine::make_id<engine::ConstId>(a)}, true);
  auto atom = [&](std::size_t r, std::size_t c) { return engine::make_id<AtomId>(r * side + c); };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> w(0.2, 1.5);
  for (std::size_t r = 0; r < side; ++r)
    for (std::size_t c = 0; c < side; ++c) {
      if (c + 1 < side)
        net.add_feature(w(rng), (r + c) % 9 == 4, false, 0,
                        {{Literal::make(atom(r, c), true), Literal::make(atom(r, c + 1), false)}});
      if (r + 1 < side)
        net.add_feature(w(rng), false, false, 0,
                        {{Literal::make(atom(r, c), false), Literal::make(atom(r + 1, c), true)}});
    }
  net.finalize();
  EXPECT_THROW((void)engine::log_partition_exact(net), engine::InferenceError);
  PriorApproxOptions approx;
  for (ReduceKind kind : {ReduceKind::Sum, ReduceKind::CountHard, ReduceKind::Max}) {
    const double exact = reduce_query_atoms(net, kind, 1 << 20, nullptr).log_value;
    const auto a = reduce_query_atoms(net, kind, 16, &approx);
    EXPECT_EQ(a.approximated_components, 1u);
    EXPECT_EQ(a.largest_approximated_atoms, 36u);
    EXPECT_NEAR(a.log_value, exact, kind == ReduceKind::Max ? 1e-9 : 0.1) << int(kind);
  }
}

}  // namespace
}  // namespace ksmc::scene
