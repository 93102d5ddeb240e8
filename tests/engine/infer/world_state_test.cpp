// The incremental state: flip_delta predicts what flip does; counts match a recomputation.
#include <gtest/gtest.h>

#include "engine/infer/world_state.hpp"
#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine {
namespace {

TEST(WorldState, FlipDeltaMatchesFlipAndRecomputation) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    GroundNetwork net = testing::random_network(seed, 9, 20, 3, 0, true);
    infer_detail::WorldState st(net);
    std::mt19937_64 gen(seed);
    for (int step = 0; step < 200; ++step) {
      auto x = static_cast<std::uint32_t>(gen() % net.num_atoms());
      double ds = 0;
      std::int64_t dh = 0;
      st.flip_delta(x, ds, dh);
      const double s0 = st.score();
      const auto h0 = static_cast<std::int64_t>(st.hard_violations());
      st.flip(x);
      EXPECT_NEAR(st.score() - s0, ds, 1e-9) << "seed " << seed << " step " << step;
      EXPECT_EQ(static_cast<std::int64_t>(st.hard_violations()) - h0, dh);
    }
    const double score = st.score();
    const std::uint64_t hard = st.hard_violations();
    const std::size_t violated = st.violated_features().size();
    st.assign(std::vector<std::uint8_t>(st.values()));
    EXPECT_NEAR(st.score(), score, 1e-9);
    EXPECT_EQ(st.hard_violations(), hard);
    EXPECT_EQ(st.violated_features().size(), violated);
  }
}

}  // namespace
}  // namespace ksmc::engine
