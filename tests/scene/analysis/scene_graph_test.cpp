#include "scene/analysis/scene_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene/render/graph_render.hpp"
#include "scene/render/overlay.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

/// T, 1 on T, 2 on 1, 3 leaning on 1 (unstable), 4 piercing 2.
struct Fixture {
  Scene scene;
  SceneEvidence ev;
  SceneMarginals m;
  Fixture() {
    scene.camera = testing::test_camera();
    scene.table = testing::test_table();
    std::mt19937_64 rng(1);
    const Eigen::Vector3d h(0.03, 0.03, 0.03);
    testing::add_object(scene, "1", h, testing::make_pose({0, 0, 0.03}), 8, 0.0, rng);
    testing::add_object(scene, "2", h, testing::make_pose({0, 0, 0.09}), 8, 0.0, rng);
    testing::add_object(scene, "3", h, testing::make_pose({0.07, 0, 0.04}, 0.4), 0, 0.0, rng);
    testing::add_object(scene, "4", h, testing::make_pose({0, 0, 0.13}), 0, 0.0, rng);
    const std::size_t n = 5;
    ev.num_bodies = n;
    ev.stable = {1, 1, 1, 0, 1};
    ev.hover.assign(n, 0);
    ev.contact.assign(n * n, 0);
    ev.intersect.assign(n * n, 0);
    ev.higher.assign(n * n, 0);
    auto sym = [&](std::vector<std::uint8_t>& m, std::size_t a, std::size_t b) {
      m[a * n + b] = m[b * n + a] = 1;
    };
    sym(ev.contact, 0, 1);
    sym(ev.contact, 1, 2);
    sym(ev.contact, 1, 3);
    sym(ev.contact, 0, 3);
    sym(ev.intersect, 2, 4);
    for (std::size_t a = 1; a < n; ++a) ev.higher[a * n + 0] = 1;
    ev.higher[2 * n + 1] = ev.higher[4 * n + 2] = ev.higher[4 * n + 1] = 1;
    m.predicates = {"supportive", "false", "hidden"};
    m.p = {{0.9, 0.0, 0.0}, {0.8, 0.05, 0.2}, {0.1, 0.5, 0.3}, {0.1, 0.2, 0.61}, {0.0, 0.93, 0.45}};
    m.method = "exact";
  }
};

TEST(SceneGraph, Decisions) {
  EXPECT_EQ(decide(0.61), Decision::Yes);
  EXPECT_EQ(decide(0.6), Decision::Undecided);
  EXPECT_EQ(decide(0.4), Decision::Undecided);
  EXPECT_EQ(decide(0.39), Decision::No);
  EXPECT_EQ(decide(std::nan("")), Decision::Unknown);
}

TEST(SceneGraph, EdgesFollowRuleR10) {
  const Fixture f;
  const SceneGraph g = build_scene_graph(f.scene, f.ev, f.m);
  ASSERT_EQ(g.nodes.size(), 5u);
  using K = SceneGraphEdge::Kind;
  std::vector<std::tuple<K, std::size_t, std::size_t>> edges;
  for (const auto& e : g.edges) edges.emplace_back(e.kind, e.from, e.to);
  const std::vector<std::tuple<K, std::size_t, std::size_t>> want = {
      {K::Support, 0, 1},
      {K::Support, 1, 2},  // arrows from supporter to supported
      {K::Contact, 0, 3},
      {K::Contact, 1, 3},  // 3 is not stable: undirected
      {K::Intersect, 2, 4}};
  EXPECT_EQ(edges, want);
  EXPECT_EQ(g.nodes[4].false_estimate, Decision::Yes);
  EXPECT_EQ(g.nodes[3].hidden_below, Decision::Yes);
  EXPECT_EQ(g.nodes[2].false_estimate, Decision::Undecided);
}

TEST(SceneGraph, TextInThePapersForm) {
  const Fixture f;
  const std::string text = format_scene_graph(build_scene_graph(f.scene, f.ev, f.m));
  EXPECT_NE(text.find("false(4)=0.930, hidden(4)=0.450"), std::string::npos) << text;
  EXPECT_NE(text.find("false estimate; undecided: hidden"), std::string::npos) << text;
  EXPECT_NE(text.find("false(3)=0.200, hidden(3)=0.610"), std::string::npos) << text;
  EXPECT_NE(text.find("hidden object below"), std::string::npos) << text;
  EXPECT_NE(text.find("  T -> 1   stable support\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  1 -- 3   unstable contact\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  2 xx 4   intersection\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("false(T)"), std::string::npos) << "the table is not listed";
}

TEST(GraphRender, DotHasArrowsLinesAndColours) {
  const Fixture f;
  const std::string dot = scene_graph_dot(build_scene_graph(f.scene, f.ev, f.m));
  EXPECT_NE(dot.find("n0 -> n1;"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n1 -> n3 [dir=none"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n2 -> n4 [dir=none, style=dashed, color=red"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n4 [label=\"4\\nbox\\nfalse 0.93  hidden 0.45\", fillcolor=\"#ff6060\""),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("n3 [label=\"3\\nbox\\nfalse 0.20  hidden 0.61\", fillcolor=cyan"),
            std::string::npos)
      << dot;
}

TEST(GraphRender, RendersSvgAndPngAtomically) {
  const Fixture f;
  const SceneGraph g = build_scene_graph(f.scene, f.ev, f.m);
  const auto dir = std::filesystem::temp_directory_path() / "ksmc_graph_render_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string svg = (dir / "g.svg").string(), png = (dir / "g.png").string();
  render_dot(scene_graph_dot(g), svg, "svg");
  render_dot(scene_graph_dot(g), png, "png");
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  std::ifstream pin(png, std::ios::binary);
  char magic[4] = {};
  pin.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_THROW(render_dot("digraph {", (dir / "bad.svg").string(), "svg"), RenderError);
  EXPECT_THROW(render_dot(scene_graph_dot(g), (dir / "g.gif").string(), "gif"), RenderError);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2) << "no temporary files left behind";
}

TEST(Overlay, DrawsOnABlankCanvas) {
  const Fixture f;
  const SceneGraph g = build_scene_graph(f.scene, f.ev, f.m);
  const auto dir = std::filesystem::temp_directory_path() / "ksmc_overlay_test";
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "o.png").string();
  std::vector<Pose> poses;
  for (const auto& o : f.scene.objects) poses.push_back(o.pose_table);
  write_overlay(f.scene, poses, g, png);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  Scene bad = f.scene;
  bad.camera.image = "does-not-exist.png";
  EXPECT_THROW(write_overlay(bad, poses, g, png), RenderError);
}

}  // namespace
}  // namespace ksmc::scene
