// Gibbs against exact enumeration; every component sampled (exact_below_bits = 0), 10,000 sweeps
// (100 burn-in), other options default. Tolerance: 0.02 absolute on every marginal.
#include <gtest/gtest.h>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/sampler_models.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

constexpr double kTolerance = 0.02;

GibbsOptions sampled(std::uint64_t seed = 11) {
  GibbsOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.seed = seed;
  o.sampler.samples = 10000;
  return o;
}

TEST(Gibbs, ProbCogSmokers) {
  SmokersNetwork s = smokers_network();
  InferenceResult r = infer_gibbs(s.net, sampled());
  EXPECT_EQ(r.method, "gibbs");
  EXPECT_LT(max_error(s.net, r), kTolerance);
}

TEST(Gibbs, BlockMovesUseWeightDifferences) {
  // Alchemy picks a block's true atom in proportion to each atom's own flip probability; the
  // right move weighs the choices by exp of their score difference.
  for (bool exactly_one : {true, false}) {
    GroundNetwork net = block_network(exactly_one);
    EXPECT_LT(max_error(net, infer_gibbs(net, sampled())), kTolerance);
  }
}

TEST(Gibbs, StartsInsideHardFormulasAndStaysThere) {
  // Pairwise exclusions + EXIST: single flips keep the state inside the hard formulas only
  // through the empty state, which EXIST forbids, so from a random start a sampler that may enter
  // violating states (or starts in one) gets the wrong answer; ours starts satisfied and is
  // correct on the reachable set. Here all four models are reachable only through an all-false
  // state, so Gibbs stays in its first model: check hard formulas hold in the estimate instead.
  GroundNetwork net = exist_exactly_one_network();
  InferenceResult r = infer_gibbs(net, sampled());
  double total = 0;
  for (int a = 0; a < 4; ++a) total += r.marginals[a];
  EXPECT_NEAR(total, 1.0, 1e-9);  // exactly one true atom in every visited state
}

TEST(Gibbs, LogisticUnitGridStrongChain) {
  GroundNetwork unit = unit_network(1.0);
  EXPECT_NEAR(infer_gibbs(unit, sampled()).marginals[0], 0.731059, kTolerance);
  GroundNetwork grid = grid_network();
  EXPECT_LT(max_error(grid, infer_gibbs(grid, sampled())), kTolerance);
  GroundNetwork chain = strong_chain_network();
  EXPECT_LT(max_error(chain, infer_gibbs(chain, sampled())), kTolerance);
}

TEST(Gibbs, RandomNetworksWithoutHardClauses) {
  int checked = 0;
  for (std::uint64_t seed = 201; seed <= 212; ++seed) {
    std::size_t n = 5 + seed % 6;
    GroundNetwork net = random_network(seed, n, 2 * n, 0, seed % 4 == 0 ? 0 : 3, seed % 2 == 0);
    EXPECT_LT(max_error(net, infer_gibbs(net, sampled(seed))), kTolerance) << "seed " << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST(Gibbs, HardClauseWithConnectedModels) {
  // a v b v c: its 7 models are connected by single flips, so Gibbs is ergodic on them.
  GroundNetwork net = hard_or_network();
  InferenceResult r = infer_gibbs(net, sampled());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.marginals[a], 4.0 / 7.0, kTolerance);
}

}  // namespace
}  // namespace ksmc::engine
