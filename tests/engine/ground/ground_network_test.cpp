#include "engine/ground/ground_network.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ksmc::engine {
namespace {

// A network built by hand: atoms 0..5; features {0 v !1}, {1} ^ {2 v 0}; a block {3, 4};
// atom 5 alone.
GroundNetwork small_network() {
  GroundNetwork net;
  const ConstId c = make_id<ConstId>(0);
  for (int i = 0; i < 6; ++i) net.add_atom(make_id<PredId>(0), {&c, 1}, i < 3);
  const auto lit = [](int a, bool neg) { return Literal::make(make_id<AtomId>(a), neg); };
  net.add_feature(1.0, false, false, 0, {{lit(0, false), lit(1, true)}});
  const std::vector<Literal> flat = {lit(1, false), lit(2, false), lit(0, false)};
  const std::vector<std::uint32_t> ends = {1, 3};
  net.add_feature_flat(0.5, true, false, 1, flat, ends);
  const std::vector<AtomId> block = {make_id<AtomId>(3), make_id<AtomId>(4)};
  net.add_block(block, true);
  net.finalize();
  return net;
}

TEST(GroundNetwork, ClausesFeaturesAndOccurrences) {
  GroundNetwork net = small_network();
  ASSERT_EQ(net.num_features(), 2u);
  ASSERT_EQ(net.num_clauses(), 3u);
  EXPECT_EQ(net.feature(1).clause_begin, 1u);
  EXPECT_EQ(net.feature(1).clause_end, 3u);
  EXPECT_EQ(net.clause(2).size(), 2u);
  EXPECT_EQ(net.clause_feature(2), 1u);
  EXPECT_EQ(net.clause(0)[1], Literal::make(make_id<AtomId>(1), true));
  auto occ0 = net.atom_clauses(make_id<AtomId>(0));
  EXPECT_EQ(std::vector<std::uint32_t>(occ0.begin(), occ0.end()),
            (std::vector<std::uint32_t>{0, 2}));
  EXPECT_TRUE(net.atom_clauses(make_id<AtomId>(5)).empty());
}

TEST(GroundNetwork, ComponentsJoinFeaturesAndBlocks) {
  GroundNetwork net = small_network();
  ASSERT_EQ(net.num_components(), 3u);  // {0,1,2}, {3,4}, {5}, numbered by smallest atom
  EXPECT_EQ(net.component_atoms(0).size(), 3u);
  EXPECT_EQ(net.atom_component(make_id<AtomId>(4)), 1u);
  EXPECT_EQ(net.atom_component(make_id<AtomId>(5)), 2u);
  EXPECT_EQ(net.component_features(0).size(), 2u);
  EXPECT_TRUE(net.component_features(1).empty());
  EXPECT_EQ(net.atom_block(make_id<AtomId>(3)), 0u);
  EXPECT_EQ(net.atom_block(make_id<AtomId>(0)), GroundNetwork::kNoBlock);
}

}  // namespace
}  // namespace ksmc::engine
