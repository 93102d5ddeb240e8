// Chains on threads: determinism, thread-count independence, R-hat/ESS, stopping, progress.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "engine/infer/chains.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/rng.hpp"
#include "tests/engine/infer/sampler_models.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

McSatOptions four_chains(std::uint32_t threads) {
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.chains = 4;
  o.sampler.threads = threads;
  o.sampler.samples = 500;
  o.sampler.seed = 42;
  return o;
}

TEST(Chains, SameSeedSameMarginalsWhateverTheThreadCount) {
  SmokersNetwork s = smokers_network();
  InferenceResult one = infer_mcsat(s.net, four_chains(1));
  InferenceResult again = infer_mcsat(s.net, four_chains(1));
  InferenceResult two = infer_mcsat(s.net, four_chains(2));
  EXPECT_EQ(one.marginals, again.marginals);  // bit for bit
  EXPECT_EQ(one.marginals, two.marginals);
  EXPECT_EQ(one.samples, 2000u);
  EXPECT_EQ(one.chains, 4u);
  McSatOptions other = four_chains(1);
  other.sampler.seed = 43;
  EXPECT_NE(infer_mcsat(s.net, other).marginals, one.marginals);
}

TEST(Chains, GibbsDeterministicAcrossThreads) {
  GroundNetwork net = grid_network();
  GibbsOptions a, b;
  a.sampler.exact_below_bits = b.sampler.exact_below_bits = 0;
  a.sampler.chains = b.sampler.chains = 3;
  a.sampler.threads = 1;
  b.sampler.threads = 3;
  EXPECT_EQ(infer_gibbs(net, a).marginals, infer_gibbs(net, b).marginals);
}

TEST(Chains, RhatNearOneForMixingChainsAndEssPositive) {
  SmokersNetwork s = smokers_network();
  McSatOptions o = four_chains(2);
  InferenceResult r = infer_mcsat(s.net, o);
  ASSERT_FALSE(std::isnan(r.rhat));
  EXPECT_GE(r.rhat, 1.0);
  EXPECT_LT(r.rhat, 1.1);
  ASSERT_FALSE(r.diagnostics.empty());
  for (const AtomDiagnostics& d : r.diagnostics) {
    EXPECT_TRUE(s.net.is_query(make_id<AtomId>(d.atom)));
    EXPECT_LT(d.rhat, 1.1);
    EXPECT_GT(d.ess, 0.0);
    EXPECT_GE(d.std_error, 0.0);  // 0 for atoms fixed by the hard formulas
  }
  // 2,000 samples: the standard errors are about 0.01, above the default criterion 0.005 ...
  EXPECT_FALSE(r.converged);
  // ... and within a looser one.
  o.sampler.target_error = 0.03;
  o.sampler.min_ess = 100;
  EXPECT_TRUE(infer_mcsat(s.net, o).converged);
  ASSERT_FALSE(std::isnan(r.min_ess));
  EXPECT_GT(r.min_ess, 50.0);
  EXPECT_LE(r.min_ess, 2000.0);
}

TEST(Chains, RhatDetectsChainsStuckInDifferentModes) {
  // Gibbs cannot leave the model of the EXIST-exactly-one formulas it starts in; chains that
  // start in different models disagree, and R-hat says so.
  GroundNetwork net = exist_exactly_one_network();
  GibbsOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.chains = 6;
  o.sampler.samples = 200;
  InferenceResult r = infer_gibbs(net, o);
  EXPECT_GT(r.rhat, 1.1);
  EXPECT_FALSE(r.converged);
}

TEST(Chains, OneChainHasNoRhat) {
  GroundNetwork net = grid_network();
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.samples = 1000;
  o.sampler.target_error = 0.5;
  o.sampler.min_ess = 0;
  InferenceResult r = infer_mcsat(net, o);
  EXPECT_TRUE(std::isnan(r.rhat));
  EXPECT_EQ(r.samples, 1000u);
  EXPECT_FALSE(r.converged);  // one chain never counts as converged, whatever its errors
  for (const AtomDiagnostics& d : r.diagnostics) EXPECT_FALSE(d.ok);
}

TEST(Chains, AutomaticStopWaitsForTheCriteriaOverAllChains) {
  GroundNetwork net = grid_network();
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.chains = 4;
  o.sampler.threads = 2;
  o.sampler.target_error = 0.01;
  InferenceResult r = infer_mcsat(net, o);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.max_std_error, 0.01 + 1e-12);
  EXPECT_LT(r.rhat, 1.1);
  EXPECT_GE(r.min_ess, 400.0);
  EXPECT_EQ(r.samples % 4, 0u);  // the chains stop together
  o.sampler.threads = 1;
  EXPECT_EQ(infer_mcsat(net, o).marginals, r.marginals);  // check points, not timing, decide
}

TEST(Chains, CancelBeforeStartThrowsAndTimeBoundStopsEarly) {
  GroundNetwork net = grid_network();
  std::atomic<bool> cancel{true};
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.cancel = &cancel;
  EXPECT_THROW(infer_mcsat(net, o), InferenceError);

  McSatOptions t;
  t.sampler.exact_below_bits = 0;
  t.sampler.samples = 100'000'000;
  t.sampler.burn_in = 0;
  t.sampler.max_seconds = 0.2;
  InferenceResult r = infer_mcsat(net, t);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_LT(r.samples, 100'000'000u);
  EXPECT_GT(r.samples, 0u);
  EXPECT_NE(r.message.find("time bound"), std::string::npos) << r.message;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(Chains, ProgressReportsSamplesTimeAndFigures) {
  GroundNetwork net = grid_network();
  std::mutex m;
  std::vector<SamplerProgress> seen;
  GibbsOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.chains = 2;
  o.sampler.threads = 2;
  o.sampler.samples = 2'000'000;
  o.sampler.max_seconds = 1.2;  // progress comes every 0.25 s or so
  o.sampler.progress = [&](const SamplerProgress& p) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(p);
  };
  InferenceResult r = infer_gibbs(net, o);
  ASSERT_GE(seen.size(), 2u);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].samples, seen[i - 1].samples);
    EXPECT_GT(seen[i].seconds, seen[i - 1].seconds);
  }
  EXPECT_LE(seen.back().samples, r.samples);
  EXPECT_FALSE(std::isnan(seen.back().max_std_error));
  EXPECT_FALSE(std::isnan(seen.back().rhat));
}

// Values 1 - 1e-8 * (u + k / 2), u uniform, k the chain: a marginal next to 1 on which the chains
// disagree by 5e-9. R-hat was infinite here (smk2000 with 2 chains): it is scale-free, and plain
// sums of squares lost the within-chain variance to cancellation. Such atoms are left out.
class NearOneChain final : public infer_detail::Chain {
 public:
  NearOneChain(std::uint32_t k, std::uint64_t seed) : k_(k), rng_(seed), cur_(1, 1.0) {}
  void step() override { cur_[0] = 1.0 - 1e-8 * (rng_.uniform() + 0.5 * k_); }
  [[nodiscard]] std::span<const double> current() const override { return cur_; }

 private:
  std::uint32_t k_;
  infer_detail::Rng rng_;
  std::vector<double> cur_;
};

TEST(Chains, RhatOfAMarginalNextToOneIsNearOne) {
  SamplerOptions o;
  o.samples = 50000;
  o.chains = 2;
  const std::uint32_t atom[] = {0};
  auto out = infer_detail::run_chains(o, 1, atom, atom, [](std::uint32_t k, std::uint64_t seed) {
    return std::make_unique<NearOneChain>(k, seed);
  });
  EXPECT_EQ(out.rhat, 1.0);
  EXPECT_NEAR(out.mean[0], 1.0 - 0.75e-8, 1e-10);
  EXPECT_GT(out.max_std_error, 0.0);
  EXPECT_LT(out.max_std_error, 1e-8);  // the spread of the two chain means, 5e-9 apart
}

/// A chain whose every step takes 2 ms (a model far slower than its time bound).
class SlowChain final : public infer_detail::Chain {
 public:
  explicit SlowChain(std::uint64_t seed) : rng_(seed), cur_(1, 0.0) {}
  void step() override {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    cur_[0] = rng_.uniform() < 0.3 ? 1.0 : 0.0;
  }
  [[nodiscard]] std::span<const double> current() const override { return cur_; }

 private:
  infer_detail::Rng rng_;
  std::vector<double> cur_;
};

TEST(Chains, ABurnInLongerThanAQuarterOfTheTimeBoundIsCutAndSamplesAreKept) {
  SamplerOptions o;
  o.samples = 1'000'000;
  o.burn_in = 1'000'000;  // 2,000 s of burn-in at 2 ms a step
  o.chains = 2;
  o.max_seconds = 0.4;
  const std::uint32_t atom[] = {0};
  auto out = infer_detail::run_chains(o, 1, atom, atom, [](std::uint32_t, std::uint64_t seed) {
    return std::make_unique<SlowChain>(seed);
  });
  EXPECT_TRUE(out.stopped_early);
  EXPECT_TRUE(out.burn_in_cut);
  EXPECT_GT(out.samples, 0u);
  EXPECT_GT(out.shortest_burn_in, 0u);
  EXPECT_LT(out.shortest_burn_in, 1'000'000u);
  EXPECT_FALSE(out.converged);
  EXPECT_GE(out.mean[0], 0.0);
  EXPECT_LE(out.mean[0], 1.0);
}

TEST(Chains, AnExplicitSampleCountIsKeptWhenTheBurnInIsCut) {
  SamplerOptions o;
  o.samples = 20;
  o.burn_in = 1'000'000;
  o.chains = 1;
  o.max_seconds = 0.4;  // the cut comes after 0.1 s; 20 samples take 40 ms
  const std::uint32_t atom[] = {0};
  auto out = infer_detail::run_chains(o, 1, atom, atom, [](std::uint32_t, std::uint64_t seed) {
    return std::make_unique<SlowChain>(seed);
  });
  EXPECT_TRUE(out.burn_in_cut);
  EXPECT_LE(out.samples, 20u);
  EXPECT_GT(out.samples, 0u);
}

TEST(Chains, DerivedSeedsDiffer) {
  EXPECT_NE(derive_chain_seed(1, 0), derive_chain_seed(1, 1));
  EXPECT_NE(derive_chain_seed(1, 0), derive_chain_seed(2, 0));
  EXPECT_EQ(derive_chain_seed(9, 3), derive_chain_seed(9, 3));
}

}  // namespace
}  // namespace ksmc::engine
