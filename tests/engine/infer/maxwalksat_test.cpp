// MaxWalkSAT against the brute-force optimum.
#include <gtest/gtest.h>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/sampler_models.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

TEST(MaxWalkSat, FindsTheOptimumOfRandomNetworks) {
  int checked = 0;
  for (std::uint64_t seed = 301; seed <= 330; ++seed) {
    std::size_t n = 5 + seed % 10;
    GroundNetwork net =
        random_network(seed, n, 3 * n, seed % 3, seed % 4 == 0 ? 0 : 3, seed % 2 == 0);
    BruteForce bf = brute_force(net);
    if (std::isinf(bf.log_z)) continue;
    MaxWalkSatOptions o;
    o.seed = seed;
    o.max_flips = 20000;
    o.tries = 2;
    MapResult r = infer_map(net, o);
    EXPECT_EQ(r.hard_violations, 0u) << "seed " << seed;
    EXPECT_NEAR(r.cost, bf.best_cost, 1e-9) << "seed " << seed;
    StateCost c = evaluate_state(net, r.state);
    EXPECT_NEAR(c.cost, r.cost, 1e-12);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(MaxWalkSat, RespectsBlocks) {
  GroundNetwork net = block_network(true);
  MapResult r = infer_map(net);
  int on = 0;
  for (int a = 0; a < 4; ++a) on += r.state[a];
  EXPECT_EQ(on, 1);
  EXPECT_NEAR(r.cost, brute_force(net).best_cost, 1e-12);
  EXPECT_EQ(r.state[2], 1);  // weight 2 dominates
}

TEST(MaxWalkSat, ReportsHardViolationsSeparately) {
  GroundNetwork net;
  auto a = add_atoms(net, 2);
  hard(net, {{pos(a[0])}});
  hard(net, {{neg(a[0])}});
  soft(net, 1.5, {{pos(a[1])}});
  net.finalize();
  MaxWalkSatOptions o;
  o.max_flips = 1000;
  MapResult r = infer_map(net, o);
  EXPECT_EQ(r.hard_violations, 1u);
  EXPECT_NEAR(r.cost, 0.0, 1e-12);
  EXPECT_NE(r.message.find("hard"), std::string::npos) << r.message;
}

TEST(MaxWalkSat, SameSeedSameState) {
  GroundNetwork net = random_network(77, 14, 40, 2, 3, true);
  MaxWalkSatOptions o;
  o.seed = 5;
  o.max_flips = 5000;
  EXPECT_EQ(infer_map(net, o).state, infer_map(net, o).state);
}

TEST(MaxWalkSat, CancelStopsEarly) {
  GroundNetwork net = grid_network();
  std::atomic<bool> cancel{true};
  MaxWalkSatOptions o;
  o.cancel = &cancel;
  o.max_flips = 100'000'000;
  MapResult r = infer_map(net, o);
  // The grid's optimum (all true) costs nothing; a cancelled search may stop before it.
  EXPECT_TRUE(r.stopped_early || r.cost == 0.0);
}

// The polish: an atom no weight supports is not left true. Here a is in one soft formula of
// weight 0 only, b is supported, c is in a tautology: MAP has a, c false and b true.
TEST(MaxWalkSat, PolishLeavesNoTrueAtomWithoutSupport) {
  GroundNetwork net;
  auto a = add_atoms(net, 3);
  soft(net, 0.0, {{pos(a[0])}});
  soft(net, 2.0, {{pos(a[1])}});
  soft(net, 1.0, {{pos(a[2]), neg(a[2])}});
  net.finalize();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    MaxWalkSatOptions o;
    o.seed = seed;
    MapResult r = infer_map(net, o);
    EXPECT_EQ(r.state[0], 0) << "seed " << seed;
    EXPECT_EQ(r.state[1], 1) << "seed " << seed;
    EXPECT_EQ(r.state[2], 0) << "seed " << seed;
  }
}

// Tie groups: x1 <=> x2 by hard clauses; only the joint flip lowers the cost.
TEST(MaxWalkSat, PolishFlipsTieGroupsTogether) {
  GroundNetwork net;
  auto x = add_atoms(net, 2);
  hard(net, {{neg(x[0]), pos(x[1])}});
  hard(net, {{pos(x[0]), neg(x[1])}});
  soft(net, 1.0, {{neg(x[0])}});
  soft(net, 2.0, {{pos(x[1])}});
  net.finalize();
  MaxWalkSatOptions o;
  o.max_flips = 1;  // MaxWalkSAT barely moves; the polish must finish the job
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    o.seed = seed;
    MapResult r = infer_map(net, o);
    EXPECT_EQ(r.hard_violations, 0u);
    EXPECT_EQ(r.state, (std::vector<std::uint8_t>{1, 1})) << "seed " << seed;
  }
}

TEST(ExactMap, EqualsTheBruteForceOptimumOfRandomNetworks) {
  int checked = 0;
  for (std::uint64_t seed = 301; seed <= 340; ++seed) {
    std::size_t n = 5 + seed % 10;
    GroundNetwork net =
        random_network(seed, n, 3 * n, seed % 3, seed % 4 == 0 ? 0 : 3, seed % 2 == 0);
    BruteForce bf = brute_force(net);
    if (std::isinf(bf.log_z)) {
      EXPECT_THROW(infer_map_exact(net), InferenceError) << "seed " << seed;
      continue;
    }
    MapResult r = infer_map_exact(net);
    EXPECT_TRUE(r.optimal) << "seed " << seed;
    EXPECT_EQ(r.hard_violations, 0u) << "seed " << seed;
    EXPECT_NEAR(r.cost, bf.best_cost, 1e-9) << "seed " << seed;
    ASSERT_FALSE(std::isnan(r.lp_bound));
    EXPECT_LE(r.lp_bound, r.cost + 1e-9) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(ExactMap, RespectsBlocksAndNegativeWeights) {
  for (bool exactly_one : {true, false}) {
    GroundNetwork net = block_network(exactly_one);
    MapResult r = infer_map_exact(net);
    EXPECT_TRUE(r.optimal);
    EXPECT_NEAR(r.cost, brute_force(net).best_cost, 1e-12);
  }
  GroundNetwork net;
  auto a = add_atoms(net, 3);
  soft(net, -2.0, {{pos(a[0]), pos(a[1])}, {pos(a[2])}});  // conjunction, negative weight
  soft(net, 1.0, {{pos(a[0])}});
  soft(net, 1.5, {{pos(a[2])}});
  net.finalize();
  MapResult r = infer_map_exact(net);
  // Scores: a0 a2 true 0.5; a0 alone 1; a2 alone (a1 false) 1.5, the best.
  EXPECT_EQ(r.state, (std::vector<std::uint8_t>{0, 0, 1}));
}

}  // namespace
}  // namespace ksmc::engine
