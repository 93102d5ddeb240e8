// SampleSAT's planned annealing moves (engine/infer/sample_sat.hpp): planning them ahead with
// staged prefetching makes exactly the moves that planning each one just before it is made does.

#include "engine/infer/sample_sat.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine::infer_detail {
namespace {

TEST(SampleSat, PlanningAheadMakesTheSameMoves) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    // Big enough that the ring of planned moves wraps many times; with a block on some seeds.
    GroundNetwork net = testing::random_network(seed, 300, 600, 40, seed % 2 == 0 ? 5 : 0, true);
    std::vector<std::uint32_t> movable(net.num_atoms());
    std::iota(movable.begin(), movable.end(), 0u);
    SatState ahead(net), just_in_time(net);
    // The hard features (40 clauses of 2-3 literals over 300 atoms: satisfiable).
    for (SatState* s : {&ahead, &just_in_time}) {
      for (std::size_t f = 0; f < net.num_features(); ++f) {
        if (net.feature(f).hard) s->activate_feature(f);
      }
    }
    Rng r1(seed), r2(seed);
    ASSERT_TRUE(ahead.solve(r1, 20000, 0.5)) << "seed " << seed;
    ASSERT_TRUE(just_in_time.solve(r2, 20000, 0.5));
    ASSERT_EQ(ahead.values(), just_in_time.values());
    const std::vector<std::uint8_t> start = ahead.values();
    SampleSatParams p;
    p.flips = 3000;
    p.plan_ahead_above_bytes = 0;  // always staged
    SampleSatParams q = p;
    q.plan_ahead_above_bytes = std::numeric_limits<std::size_t>::max();  // never
    for (int sample = 0; sample < 5; ++sample) {
      ahead.sample(r1, p, movable);
      just_in_time.sample(r2, q, movable);
      ASSERT_EQ(ahead.values(), just_in_time.values()) << "seed " << seed << " sample " << sample;
      EXPECT_EQ(ahead.num_false_active(), just_in_time.num_false_active());
    }
    EXPECT_NE(ahead.values(), start) << "seed " << seed << ": the walk never moved";
    EXPECT_EQ(r1.next(), r2.next());
  }
}

}  // namespace
}  // namespace ksmc::engine::infer_detail
