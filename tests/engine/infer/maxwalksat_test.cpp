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

}  // namespace
}  // namespace ksmc::engine
