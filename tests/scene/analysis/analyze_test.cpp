// The whole analysis on the example scenes with rules/tabletop.mln (paper Fig. 1 and variants).
#include "scene/analysis/analyze.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "scene/evidence/evidence.hpp"
#include "scene/model/io.hpp"
#include "scene/render/report.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A rules file in a fresh temporary folder.
std::string write_rules(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "ksmc_analyze_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

struct Loaded {
  Scene scene;
  SceneModel model;
};

Loaded load(Scene scene, const std::string& rules) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(rules, scene, sources, diags);
  EXPECT_TRUE(sm.has_value()) << diags.render(sources);
  if (!sm) throw std::runtime_error("rules did not load");
  return {std::move(scene), std::move(*sm)};
}

Loaded fig1(const std::string& rules = kRoot + "/rules/tabletop.mln") {
  return load(load_scene(kRoot + "/examples/scenes/fig1.scene.json"), rules);
}

std::size_t body_of(const Scene& s, const std::string& id) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].id == id) return i + 1;
  throw std::runtime_error("no object " + id);
}

/// Object 6 a false estimate, object 5 hiding something, nothing else decided false or hidden.
void expect_fig1_decisions(const Scene& s, const SceneAnalysis& a) {
  for (std::size_t b = 1; b < a.graph.nodes.size(); ++b) {
    const auto& n = a.graph.nodes[b];
    const bool is6 = b == body_of(s, "6"), is5 = b == body_of(s, "5");
    EXPECT_EQ(n.false_estimate == Decision::Yes, is6) << n.id << " false=" << n.p_false;
    EXPECT_EQ(n.hidden_below == Decision::Yes, is5) << n.id << " hidden=" << n.p_hidden;
  }
}

TEST(Analyze, Fig1Decisions) {
  const auto f = fig1();
  const SceneAnalysis a = analyze_scene(f.scene, f.model, {});
  expect_fig1_decisions(f.scene, a);
  EXPECT_EQ(a.marginals.method, "exact");
  // Support arrows from the table to 1, 2, 3 as in the paper's Fig. 1.
  int supports = 0;
  for (const auto& e : a.graph.edges)
    if (e.kind == SceneGraphEdge::Kind::Support) {
      EXPECT_EQ(e.from, 0u);
      ++supports;
    }
  EXPECT_EQ(supports, 3);
}

/// Number of scene-graph facts (stable, hover, contact, intersect, higher) on which a and b differ.
int differences(const SceneEvidence& a, const SceneEvidence& b) {
  int n = 0;
  for (auto m : {&SceneEvidence::stable, &SceneEvidence::hover, &SceneEvidence::contact,
                 &SceneEvidence::intersect, &SceneEvidence::higher})
    for (std::size_t k = 0; k < (a.*m).size(); ++k) n += (a.*m)[k] != (b.*m)[k];
  return n;
}

/// Fig. 1 with the noise: 2 deg and 4 mm of pose noise on every object and 1 px of extra
/// keypoint noise (on top of the file's 0.5 px); returns the seeds whose decisions are wrong.
std::vector<std::uint64_t> fig1_noise_failures(PriorMode mode, int seeds, int& broken_before,
                                               int& broken_after) {
  std::vector<std::uint64_t> failed;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    auto f = fig1();
    const SceneEvidence clean = compute_evidence(f.scene, EvidenceOptions{});
    testing::perturb_poses(f.scene, 2.0 * std::numbers::pi / 180.0, 0.004, seed);
    std::mt19937_64 rng(1000 + seed);
    std::normal_distribution<double> n01(0, 1);
    for (auto& o : f.scene.objects)
      for (auto& px : o.keypoints.image) px += Eigen::Vector2d(n01(rng), n01(rng));
    const SceneEvidence noisy = compute_evidence(f.scene, EvidenceOptions{});
    AnalyzeOptions o;
    o.prior.mode = mode;
    const SceneAnalysis a = analyze_scene(f.scene, f.model, o);
    broken_before += differences(noisy, clean);
    broken_after += differences(a.chain.best.evidence, clean);
    bool ok = a.chain.best.log_posterior() > a.chain.initial.log_posterior();
    for (std::size_t b = 1; b < a.graph.nodes.size(); ++b) {
      const auto& node = a.graph.nodes[b];
      ok = ok && (node.false_estimate == Decision::Yes) == (b == body_of(f.scene, "6"));
      ok = ok && (node.hidden_below == Decision::Yes) == (b == body_of(f.scene, "5"));
    }
    if (!ok) failed.push_back(seed);
  }
  return failed;
}

TEST(Analyze, Fig1WithPoseAndKeypointNoise) {
  // The condition on 20 seeds with the default prior (measured: 20 of 20; also 20 of 20
  // with --prior sum and --prior max, 15 of 20 at 2 px extra noise).
  int before = 0, after = 0;
  const auto failed = fig1_noise_failures(MlnPriorOptions{}.mode, 20, before, after);
  EXPECT_TRUE(failed.empty()) << failed.size() << " seeds failed, the first " << failed.front();
  // The noise breaks the scene graph; the chain repairs most of it (measured: 306 facts of the 20
  // noisy scenes differ from the clean scene graph, 16 after the chain).
  EXPECT_GT(before, 100) << before;
  EXPECT_LE(after, before / 10) << before << " broken, " << after << " left";
}

TEST(Analyze, Fig1NoiseWithTheOtherPriors) {
  for (PriorMode mode : {PriorMode::Sum, PriorMode::Max}) {
    int before = 0, after = 0;
    const auto failed = fig1_noise_failures(mode, 10, before, after);
    EXPECT_LE(failed.size(), 1u) << prior_mode_name(mode);
  }
}

TEST(Analyze, ReportJson) {
  const auto f = fig1();
  AnalyzeOptions o;
  o.ddmcmc.iterations = 12;
  o.ddmcmc.min_sweeps = 0;  // exactly 12 iterations
  // Options without an effect on this chain (no snap moves, fixed tolerances), to see them echoed.
  o.ddmcmc.snap_sigma_m = 0.002;
  o.prior.evidence.tilt_dof = 2;
  o.prior.evidence.intersect_uncertainty_k = 2.0;  // read only under uncertainty (k > 0)
  o.prior.evidence.intersect_scope = TestScope::Scene;
  o.prior.evidence.contact_scope = TestScope::Scene;
  o.likelihood.pose_prior_depth_dof = 3;
  const SceneAnalysis a = analyze_scene(f.scene, f.model, o);
  const auto j = nlohmann::json::parse(analysis_report_json(f.scene, a, o, "rules.mln"));
  const auto& opt = j["options"];
  EXPECT_EQ(opt["snap_rate"], 0.0);
  EXPECT_EQ(opt["snap_sigma_m"], 0.002);
  EXPECT_EQ(opt["pose_prior_depth_dof"], 3.0);
  EXPECT_EQ(opt["pose_prior_depth_m"], 0.0);
  EXPECT_EQ(opt["min_sweeps"], 0);
  EXPECT_EQ(opt["likelihood"], "gaussian");
  EXPECT_EQ(opt["candidate_weights"], "likelihood");
  EXPECT_EQ(opt["polish_rounds"], 0);
  EXPECT_EQ(j["polish_moves"], 0);
  EXPECT_EQ(opt["evidence"]["tilt_dof"], 2);
  EXPECT_EQ(opt["evidence"]["rest_heights"], false);
  EXPECT_EQ(opt["evidence"]["intersect_scope"], "scene");
  EXPECT_EQ(opt["evidence"]["contact_scope"], "scene");
  EXPECT_EQ(opt["evidence"]["tilt_scope"], "single");
  // The K each test uses in this 6-object scene: Sidak's for the scene scopes.
  EXPECT_DOUBLE_EQ(opt["evidence"]["intersect_k_of_scene"].get<double>(), sidak_k(2.0, 6));
  EXPECT_DOUBLE_EQ(opt["evidence"]["contact_k_of_scene"].get<double>(), 0.0);
  EXPECT_EQ(opt["evidence"]["uncertainty_k"], 0.0);
  EXPECT_EQ(opt["evidence"]["higher_overlap_m"], -1.0);
  EXPECT_EQ(opt["soft_evidence"]["samples"], 0);
  EXPECT_EQ(j["format"], "ksmc-scene-analysis");
  EXPECT_EQ(j["iterations"].size(), 12u);
  EXPECT_EQ(j["planned_iterations"], 12);
  EXPECT_EQ(j["converged"], false);
  EXPECT_EQ(j["options"]["iterations"], 12);
  EXPECT_DOUBLE_EQ(j["acceptance_rate"].get<double>(), a.chain.acceptance_rate());
  EXPECT_EQ(j["before"]["poses_table_frame"].size(), 6u);
  EXPECT_EQ(j["after"]["evidence"]["hover"], nlohmann::json::array({"5"}));
  EXPECT_NEAR(j["marginals"]["bodies"]["6"]["false"].get<double>(),
              a.marginals.get(body_of(f.scene, "6"), "false"), 1e-12);
  EXPECT_TRUE(j["timings_s"]["total"].is_number());
  EXPECT_EQ(j["iterations"][0]["object"], f.scene.objects[0].constant);
}

TEST(Analyze, StackStaysAStack) {
  // The two-box stack keeps its support relations under every prior.
  const auto l =
      load(load_scene(kRoot + "/examples/scenes/stack2.scene.json"), kRoot + "/rules/tabletop.mln");
  for (PriorMode mode : {PriorMode::Mean, PriorMode::Sum, PriorMode::Max}) {
    AnalyzeOptions o;
    o.prior.mode = mode;
    const SceneAnalysis a = analyze_scene(l.scene, l.model, o);
    for (std::size_t b = 1; b < a.graph.nodes.size(); ++b) {
      EXPECT_NE(a.graph.nodes[b].false_estimate, Decision::Yes) << b;
      EXPECT_NE(a.graph.nodes[b].hidden_below, Decision::Yes) << b;
    }
    int supports = 0;
    for (const auto& e : a.graph.edges) supports += e.kind == SceneGraphEdge::Kind::Support;
    EXPECT_EQ(supports, 2) << prior_mode_name(mode);
  }
}

TEST(Analyze, PriorModesOnTheSunkStack) {
  // The stack's scene graph and the same boxes sunk into each other (the PnP fits of the first
  // camera): the sum ranks the sunk variant higher (r10 pins four query atoms of the stack:
  // 64 completions against 1024), mean and max rank the stack higher by one r16 weight.
  const auto l =
      load(load_scene(kRoot + "/examples/scenes/stack2.scene.json"), kRoot + "/rules/tabletop.mln");
  std::vector<Pose> stack;
  for (const auto& o : l.scene.objects) stack.push_back(o.pose_table);
  const SceneEvidence good = compute_evidence(l.scene, stack, EvidenceOptions{});
  SceneEvidence sunk = good;
  for (auto [a, b] : {std::pair{0, 1}, std::pair{1, 2}})
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      sunk.contact[x * 3 + y] = 0;
      sunk.intersect[x * 3 + y] = 1;
    }
  std::map<PriorMode, double> gap;
  for (PriorMode mode : {PriorMode::Mean, PriorMode::Sum, PriorMode::Max}) {
    MlnPriorOptions po;
    po.mode = mode;
    MlnScenePrior prior(l.scene, l.model, po);
    gap[mode] = prior.evaluate_evidence(good).log_prior - prior.evaluate_evidence(sunk).log_prior;
  }
  EXPECT_NEAR(gap[PriorMode::Sum], 46.856 - 47.427, 2e-3);
  EXPECT_NEAR(gap[PriorMode::Mean], (46.856 - std::log(64.0)) - (47.427 - std::log(1024.0)), 2e-3);
  EXPECT_NEAR(gap[PriorMode::Max], std::log(9.0), 1e-9);
}

TEST(Analyze, SceneWithoutKeypointsStillRuns) {
  auto f = fig1();
  for (auto& o : f.scene.objects) o.keypoints = {};
  const SceneAnalysis a = analyze_scene(f.scene, f.model, {});
  EXPECT_EQ(a.chain.steps.size(), AnalyzeOptions{}.ddmcmc.iterations);
  expect_fig1_decisions(f.scene, a);
}

TEST(Analyze, ReproducibleForASeed) {
  const auto f = fig1();
  AnalyzeOptions o;
  o.ddmcmc.iterations = 40;
  o.ddmcmc.seed = 5;
  const auto a = analyze_scene(f.scene, f.model, o), b = analyze_scene(f.scene, f.model, o);
  ASSERT_EQ(a.chain.steps.size(), b.chain.steps.size());
  for (std::size_t t = 0; t < a.chain.steps.size(); ++t)
    EXPECT_EQ(a.chain.steps[t].log_posterior(), b.chain.steps[t].log_posterior());
  for (std::size_t b2 = 0; b2 < a.graph.nodes.size(); ++b2)
    EXPECT_EQ(a.graph.nodes[b2].p_false, b.graph.nodes[b2].p_false);
}

TEST(Analyze, RuleWeightIsData) {
  const std::string base = read_text(kRoot + "/rules/tabletop.mln");
  const std::string r14 = "log(0.90/0.10)  intersect(o1, o2) => false(o1) v false(o2)";
  ASSERT_NE(base.find(r14), std::string::npos);
  std::string weaker = base;
  weaker.replace(weaker.find(r14), r14.size(), "0.2  intersect(o1, o2) => false(o1) v false(o2)");
  const auto f = fig1();
  const auto w = fig1(write_rules("weaker_r14.mln", weaker));
  const std::size_t six = body_of(f.scene, "6");
  const double p_default = analyze_scene(f.scene, f.model, {}).marginals.get(six, "false");
  const double p_weaker = analyze_scene(w.scene, w.model, {}).marginals.get(six, "false");
  EXPECT_LT(p_weaker, p_default - 0.1);
}

TEST(Analyze, AddedRuleTakesEffect) {
  const std::string base = read_text(kRoot + "/rules/tabletop.mln");
  const auto f = fig1();
  const auto g = fig1(write_rules("hover_false.mln", base + "\n3  hover(o1) => false(o1)\n"));
  const std::size_t five = body_of(f.scene, "5");
  const double before = analyze_scene(f.scene, f.model, {}).marginals.get(five, "false");
  const double after = analyze_scene(g.scene, g.model, {}).marginals.get(five, "false");
  EXPECT_GT(after, before + 0.2);
}

TEST(Analyze, PriorByHandAndCache) {
  // One soft rule over two stable bodies (table and a mug): log sum over false(T), false(mug)
  // of exp(w * n) = 2 log(1 + e^w).
  const std::string rules =
      "stable(object)\ntable(object)\nfalse(object)\n1.5  stable(o) => !false(o)\n";
  const auto l = load(load_scene(kRoot + "/examples/scenes/lone.scene.json"),
                      write_rules("one_rule.mln", rules));
  MlnPriorOptions sum_mode;
  sum_mode.mode = PriorMode::Sum;
  MlnScenePrior prior(l.scene, l.model, sum_mode);
  MlnPriorOptions max_mode;
  max_mode.mode = PriorMode::Max;
  MlnScenePrior max_prior(l.scene, l.model, max_mode);  // the MAP world's score
  MlnScenePrior mean_prior(l.scene, l.model);           // default: sum minus log #completions
  std::vector<Pose> poses;
  for (const auto& o : l.scene.objects) poses.push_back(o.pose_table);
  EXPECT_NEAR(max_prior.evaluate(poses).log_prior, 2 * 1.5, 1e-9);
  const auto first = prior.evaluate(poses);
  EXPECT_NEAR(first.log_prior, 2 * std::log(1 + std::exp(1.5)), 1e-9);
  // No hard rule: all 4 completions of false(T), false(mug) count.
  EXPECT_NEAR(mean_prior.evaluate(poses).log_prior, first.log_prior - std::log(4.0), 1e-9);
  EXPECT_FALSE(first.cache_hit);
  const auto second = prior.evaluate(poses);
  EXPECT_TRUE(second.cache_hit);
  EXPECT_EQ(prior.stats().groundings, 1u);
  // Lifted 1 mm the mug still stands on the table: same evidence, same cached prior.
  poses[0].translation().z() += 0.001;
  const auto lifted = prior.evaluate(poses);
  EXPECT_TRUE(lifted.cache_hit);
  EXPECT_EQ(lifted.log_prior, first.log_prior);
  // Tipped over 45 degrees it is not stable: its grounding is true by evidence (w) and
  // false(mug) is free (log 2).
  poses[0].linear() =
      Eigen::AngleAxisd(0.785, Eigen::Vector3d::UnitX()).toRotationMatrix() * poses[0].linear();
  const auto tipped = prior.evaluate(poses);
  EXPECT_NEAR(tipped.log_prior, std::log(1 + std::exp(1.5)) + 1.5 + std::log(2.0), 1e-9);
  EXPECT_NEAR(max_prior.evaluate(poses).log_prior, 2 * 1.5, 1e-9);
  EXPECT_NEAR(mean_prior.evaluate(poses).log_prior, tipped.log_prior - std::log(4.0), 1e-9);
}

TEST(Analyze, HardRuleBrokenMeansPriorZero) {
  // A hard rule the sunk example breaks: nothing may intersect the table.
  const std::string rules =
      "table(object)\nintersect(object, object)\nfalse(object)\n"
      "table(t) => !intersect(t, o).\n1  false(o)\n";
  const auto l = load(load_scene(kRoot + "/examples/scenes/sunk.scene.json"),
                      write_rules("no_sinking.mln", rules));
  MlnScenePrior prior(l.scene, l.model);
  std::vector<Pose> poses;
  for (const auto& o : l.scene.objects) poses.push_back(o.pose_table);
  const auto e = prior.evaluate(poses);
  EXPECT_EQ(e.log_prior, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(e.violation.empty());
  // The keypoints fix the box's depth to about a millimetre, so the chain cannot lift it 1.5 cm:
  // no hypothesis satisfies the rule, and the analysis says so.
  EXPECT_THROW((void)analyze_scene(l.scene, l.model, {}), PriorError);
  // A measured pose sunk 4 mm while the keypoints show the box on the table: the chain finds a
  // pose that satisfies the rule.
  auto lone = load(load_scene(kRoot + "/examples/scenes/lone.scene.json"),
                   write_rules("no_sinking.mln", rules));
  lone.scene.objects[0].pose_table.translation().z() -= 0.004;
  const SceneAnalysis a = analyze_scene(lone.scene, lone.model, {});
  EXPECT_EQ(a.chain.initial.log_prior, -std::numeric_limits<double>::infinity());
  EXPECT_GT(a.chain.best.log_prior, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(a.chain.best.evidence.at(a.chain.best.evidence.intersect, 0, 1));
  EXPECT_GT(a.chain.best.log_likelihood, a.chain.initial.log_likelihood);
}

TEST(Analyze, PriorApproximatedPastTheBoundsAndSaysSo) {
  // Bounds so low that every multi-atom component of Fig. 1 is approximated: the prior stays
  // within the AIS error of the exact value and the statistics say it was approximated.
  const auto f = fig1();
  std::vector<Pose> poses;
  for (const auto& o : f.scene.objects) poses.push_back(o.pose_table);
  for (PriorMode mode : {PriorMode::Mean, PriorMode::Sum, PriorMode::Max}) {
    MlnPriorOptions exact_options, low;
    exact_options.mode = low.mode = mode;
    low.exact.max_component_atoms = 1;
    low.max_elimination_entries = 2;
    MlnScenePrior exact(f.scene, f.model, exact_options), approx(f.scene, f.model, low);
    const double want = exact.evaluate(poses).log_prior;
    const double got = approx.evaluate(poses).log_prior;
    EXPECT_NEAR(got, want, mode == PriorMode::Max ? 1e-9 : 0.1) << prior_mode_name(mode);
    EXPECT_EQ(exact.stats().approximations, 0u);
    EXPECT_EQ(approx.stats().approximations, 1u);
    EXPECT_GE(approx.stats().largest_approximated_atoms, 3u);
    low.approximate = false;
    MlnScenePrior refuse(f.scene, f.model, low);
    EXPECT_THROW((void)refuse.evaluate(poses), PriorError);
  }
}

TEST(Analyze, McSatMarginalsStableAcrossSeeds) {
  // The default MC-SAT settings with every component sampled (no exact shortcut): within 0.01 of
  // the exact marginals for every seed (measured on Fig. 1 and six synthetic 9-14 object scenes:
  // at most 0.006 off, 0.0085 apart over 5 seeds; docs/scene-analysis.md).
  const auto f = fig1();
  const SceneAnalysis a = analyze_scene(f.scene, f.model, {});
  MarginalOptions exact_options;
  exact_options.method = QueryMethod::Exact;
  const SceneMarginals exact = infer_scene_marginals(f.model, a.chain.best.evidence, exact_options);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    MarginalOptions o;
    o.method = QueryMethod::McSat;
    o.mcsat.sampler.seed = seed;
    o.mcsat.sampler.exact_below_bits = 0;
    const SceneMarginals m = infer_scene_marginals(f.model, a.chain.best.evidence, o);
    for (std::size_t b = 0; b < exact.p.size(); ++b)
      for (std::size_t k = 0; k < exact.p[b].size(); ++k)
        if (!std::isnan(exact.p[b][k]))
          EXPECT_NEAR(m.p[b][k], exact.p[b][k], 0.01) << seed << " " << b << " " << k;
  }
}

}  // namespace
}  // namespace ksmc::scene
