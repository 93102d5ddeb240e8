// Exact enumeration against closed forms, ProbCog's published values and a brute-force oracle.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/smokers_network.hpp"
#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

TEST(InferExact, SingleUnitFeatureIsLogistic) {
  GroundNetwork net;
  auto a = add_atoms(net, 1);
  soft(net, 1.0, {{pos(a[0])}});
  net.finalize();
  InferenceResult r = infer_exact(net);
  EXPECT_NEAR(r.marginals[0], 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(r.marginals[0], 0.731059, 1e-6);  // LoMRF binomial reference
  EXPECT_NEAR(log_partition_exact(net), std::log(1.0 + std::exp(1.0)), 1e-12);
}

TEST(InferExact, ProbCogSmokersMatchesPublishedValues) {
  SmokersNetwork s = smokers_network();
  InferenceResult r = infer_exact(s.net);
  for (int x = 0; x < 2; ++x) {
    EXPECT_NEAR(r.marginals[index(s.smokes[x])], 0.3537297423387627, 1e-9);
    EXPECT_NEAR(r.marginals[index(s.cancer[x])], 0.5902867352545694, 1e-9);
  }
  EXPECT_NEAR(r.marginals[index(s.friends[0][0])], 0.5, 1e-9);
  EXPECT_NEAR(r.marginals[index(s.friends[0][1])], 0.41747433291422187, 1e-9);
  EXPECT_NEAR(log_partition_exact(s.net), 13.375896794853105, 1e-9);
}

TEST(InferExact, FreeBlockIsUniform) {
  GroundNetwork net;
  auto a = add_atoms(net, 6);
  net.add_block(a, true);
  net.finalize();
  InferenceResult r = infer_exact(net);
  for (AtomId x : a) EXPECT_NEAR(r.marginals[index(x)], 1.0 / 6.0, 1e-12);  // LoMRF multinomial
  EXPECT_NEAR(log_partition_exact(net), std::log(6.0), 1e-12);
}

TEST(InferExact, BlockWithWeightsIsSoftmax) {
  for (bool exactly_one : {true, false}) {
    GroundNetwork net;
    auto a = add_atoms(net, 3);
    soft(net, 0.5, {{pos(a[0])}});
    soft(net, 1.0, {{pos(a[1])}});
    soft(net, 2.0, {{pos(a[2])}});
    net.add_block(a, exactly_one);
    net.finalize();
    double z = std::exp(0.5) + std::exp(1.0) + std::exp(2.0) + (exactly_one ? 0.0 : 1.0);
    InferenceResult r = infer_exact(net);
    EXPECT_NEAR(r.marginals[0], std::exp(0.5) / z, 1e-12);
    EXPECT_NEAR(r.marginals[1], std::exp(1.0) / z, 1e-12);
    EXPECT_NEAR(r.marginals[2], std::exp(2.0) / z, 1e-12);
    EXPECT_NEAR(log_partition_exact(net), std::log(z), 1e-12);
  }
}

TEST(InferExact, HardEquivalenceAndConjunctionFeature) {
  GroundNetwork net;
  auto a = add_atoms(net, 3);
  hard(net, {{neg(a[0]), pos(a[1])}, {pos(a[0]), neg(a[1])}});  // a0 <=> a1
  soft(net, 1.0, {{pos(a[0])}});
  soft(net, 2.0, {{pos(a[1])}, {pos(a[2])}});  // a1 ^ a2 as one feature
  net.finalize();
  // States (a0=a1, a2): (0,0):1 (0,1):1 (1,0):e (1,1):e^3.
  double z = 2 + std::exp(1.0) + std::exp(3.0);
  InferenceResult r = infer_exact(net);
  EXPECT_NEAR(r.marginals[0], (std::exp(1.0) + std::exp(3.0)) / z, 1e-12);
  EXPECT_NEAR(r.marginals[1], r.marginals[0], 1e-12);
  EXPECT_NEAR(r.marginals[2], (1 + std::exp(3.0)) / z, 1e-12);
}

TEST(InferExact, RandomNetworksMatchBruteForce) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::size_t n = 4 + seed % 9;
    GroundNetwork net =
        random_network(seed, n, 2 * n, seed % 3, seed % 4 == 0 ? 0 : 3, seed % 2 == 0);
    BruteForce bf = brute_force(net);
    if (std::isinf(bf.log_z)) {
      EXPECT_THROW(infer_exact(net), InferenceError) << "seed " << seed;
      EXPECT_TRUE(std::isinf(log_partition_exact(net)));
      continue;
    }
    InferenceResult r = infer_exact(net);
    for (std::size_t a = 0; a < n; ++a) {
      EXPECT_NEAR(r.marginals[a], bf.marginals[a], 1e-10) << "seed " << seed << " atom " << a;
    }
    EXPECT_NEAR(log_partition_exact(net), bf.log_z, 1e-9) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

TEST(InferExact, ComponentsAddAndLogConstantCounts) {
  GroundNetwork net;
  auto a = add_atoms(net, 4);
  soft(net, 1.5, {{pos(a[0]), pos(a[1])}});
  soft(net, 0.7, {{neg(a[2]), pos(a[3])}});
  soft(net, 2.0, {});  // no clauses: always satisfied
  net.add_log_constant(0.25);
  net.finalize();
  BruteForce bf = brute_force(net);
  EXPECT_NEAR(log_partition_exact(net), bf.log_z, 1e-12);
  EXPECT_NEAR(log_partition_exact(net),
              std::log(3 * std::exp(1.5) + 1) + std::log(3 * std::exp(0.7) + 1) + 2.0 + 0.25,
              1e-12);
  EXPECT_EQ(net.num_components(), 2u);
}

TEST(InferExact, RefusesLargeComponentWithClearMessage) {
  GroundNetwork net;
  auto a = add_atoms(net, 30);
  for (std::size_t i = 0; i + 1 < a.size(); ++i) soft(net, 1.0, {{neg(a[i]), pos(a[i + 1])}});
  net.finalize();
  try {
    infer_exact(net);
    FAIL() << "expected InferenceError";
  } catch (const InferenceError& e) {
    EXPECT_NE(std::string(e.what()).find("30 unknown atoms (2^30 states)"), std::string::npos)
        << e.what();
  }
  ExactOptions bigger;
  bigger.max_component_atoms = 30;
  EXPECT_EQ(bigger.validate(), "");
}

TEST(InferExact, BlockCountsAsOneVariable) {
  // 40 atoms in one exactly-one block are 40 states, far below 2^26.
  GroundNetwork net;
  auto a = add_atoms(net, 40);
  for (std::size_t i = 0; i < a.size(); ++i) soft(net, 0.1 * static_cast<double>(i), {{pos(a[i])}});
  net.add_block(a, true);
  net.finalize();
  InferenceResult r = infer_exact(net);
  double z = 0;
  for (std::size_t i = 0; i < a.size(); ++i) z += std::exp(0.1 * static_cast<double>(i));
  EXPECT_NEAR(r.marginals[39], std::exp(3.9) / z, 1e-12);
}

TEST(InferExact, UnsatisfiableHardFeatures) {
  GroundNetwork net;
  auto a = add_atoms(net, 2);
  hard(net, {{pos(a[0])}});
  hard(net, {{neg(a[0])}});
  soft(net, 1.0, {{pos(a[1])}});
  net.finalize();
  EXPECT_THROW(infer_exact(net), InferenceError);
  EXPECT_EQ(log_partition_exact(net), -std::numeric_limits<double>::infinity());

  GroundNetwork empty_clause;
  add_atoms(empty_clause, 1);
  hard(empty_clause, {{}});
  empty_clause.finalize();
  EXPECT_EQ(log_partition_exact(empty_clause), -std::numeric_limits<double>::infinity());
  EXPECT_THROW(infer_exact(empty_clause), InferenceError);
}

TEST(InferExact, EvidenceViolatingHardGivesZeroPrior) {
  GroundNetwork net;
  add_atoms(net, 1);
  net.set_hard_violation("stable(B1) => table(B1)");
  net.finalize();
  EXPECT_EQ(log_partition_exact(net), -std::numeric_limits<double>::infinity());
  EXPECT_THROW(infer_exact(net), InferenceError);
}

TEST(InferExact, EmptyNetwork) {
  GroundNetwork net;
  net.add_log_constant(1.25);
  net.finalize();
  EXPECT_TRUE(infer_exact(net).marginals.empty());
  EXPECT_NEAR(log_partition_exact(net), 1.25, 1e-15);
}

}  // namespace
}  // namespace ksmc::engine
