// rules/tabletop_extended.mln's rules beyond Table 2, on hand-made scene graphs: r18 decides a
// tilted object that touches one body only (a false estimate stuck in a box), and leaves a leaning
// board (two contacts) as Table 2 does.
#include <gtest/gtest.h>

#include "scene/analysis/marginals.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

// Bodies T, 1, 2: 1 stands on the table; 2 is tilted, above both, touching 1 (and the table too
// when `board`).
struct Graph {
  Scene scene;
  SceneEvidence ev;
};

Graph tilted_on_one(bool board) {
  Graph g;
  g.scene.camera = testing::test_camera();
  g.scene.table = testing::test_table();
  std::mt19937_64 rng(1);
  testing::add_object(g.scene, "1", {0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0.05}), 0, 0,
                      rng);
  testing::add_object(g.scene, "2", {0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0.15}), 0, 0,
                      rng);
  const std::size_t n = 3;
  SceneEvidence& ev = g.ev;
  ev.num_bodies = n;
  ev.stable = {1, 1, 0};
  ev.hover = {0, 0, 0};
  ev.contact.assign(n * n, 0);
  ev.intersect.assign(n * n, 0);
  ev.higher.assign(n * n, 0);
  auto both = [n](std::vector<std::uint8_t>& m, std::size_t a, std::size_t b) {
    m[a * n + b] = m[b * n + a] = 1;
  };
  both(ev.contact, 0, 1);
  both(ev.contact, 1, 2);
  if (board) both(ev.contact, 0, 2);
  ev.higher[1 * n + 0] = ev.higher[2 * n + 0] = ev.higher[2 * n + 1] = 1;
  return g;
}

double p_false_of_2(const Graph& g, const std::string& rules) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(kRoot + rules, g.scene, sources, diags);
  EXPECT_TRUE(sm.has_value()) << diags.render(sources);
  if (!sm) return -1;
  return infer_scene_marginals(*sm, g.ev, {}).get(2, "false");
}

TEST(ExtendedRules, TiltedObjectTouchingOneBodyIsFalse) {
  const Graph stuck = tilted_on_one(false);
  const double paper = p_false_of_2(stuck, "/rules/tabletop.mln");
  EXPECT_GT(paper, 0.4);  // Table 2: undecided
  EXPECT_LT(paper, 0.6);
  EXPECT_GT(p_false_of_2(stuck, "/rules/tabletop_extended.mln"), 0.6);  // r18
}

TEST(ExtendedRules, LeaningBoardStaysAsInTable2) {
  const Graph board = tilted_on_one(true);
  EXPECT_NEAR(p_false_of_2(board, "/rules/tabletop_extended.mln"),
              p_false_of_2(board, "/rules/tabletop.mln"), 1e-9);
}

}  // namespace
}  // namespace ksmc::scene
