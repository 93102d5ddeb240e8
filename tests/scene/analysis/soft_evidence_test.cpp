// Soft evidence (scene/analysis/soft_evidence.hpp): contact and intersection as probabilities
// over pose draws, checked against the Gaussian's distribution function and against the
// best-state evidence when there is no uncertainty.
#include "scene/analysis/soft_evidence.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

struct Loaded {
  Scene scene;
  SceneModel model;
};

Loaded load(Scene scene, const std::string& rules = kRoot + "/rules/tabletop.mln") {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(rules, scene, sources, diags);
  EXPECT_TRUE(sm.has_value()) << diags.render(sources);
  if (!sm) throw std::runtime_error("rules did not load");
  return {std::move(scene), std::move(*sm)};
}

std::vector<Pose> poses_of(const Scene& s) {
  std::vector<Pose> out;
  for (const auto& o : s.objects) out.push_back(o.pose_table);
  return out;
}

/// One 10 cm cube whose bottom is `gap` above the table top.
Scene cube_on_table(double gap) {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(1);
  testing::add_object(s, "1", {0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0.05 + gap}), 0, 0,
                      rng);
  return s;
}

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(SoftEvidence, OptionsAndNames) {
  EXPECT_EQ(parse_soft_weights("prior"), SoftWeights::Prior);
  EXPECT_EQ(parse_soft_weights("frequency"), SoftWeights::Frequency);
  EXPECT_FALSE(parse_soft_weights("likelihood"));
  EXPECT_STREQ(soft_weights_name(SoftWeights::Prior), "prior");
  SoftEvidenceOptions o;
  EXPECT_EQ(o.samples, 0u);  // off by default in the library
  EXPECT_EQ(o.validate(), "");
  o.scale = 0;
  EXPECT_NE(o.validate().find("scale"), std::string::npos);
}

TEST(SoftEvidence, NoUncertaintyIsTheBestStateEvidence) {
  const Loaded f = load(testing::fig1_like_scene(0));
  const std::vector<Pose> poses = poses_of(f.scene);
  const std::vector<PoseFactor> zero(poses.size(), PoseFactor::Zero());
  const EvidenceOptions ev;
  MlnScenePrior prior(f.scene, f.model);
  SoftEvidenceOptions o;
  o.samples = 16;
  const MarginalOptions mo;
  const SoftSceneResult soft =
      soft_scene_marginals(f.scene, f.model, poses, zero, ev, prior, o, mo);
  EXPECT_EQ(soft.draws, 16u);
  EXPECT_EQ(soft.distinct, 1u);
  const SceneEvidence best = compute_evidence(f.scene, poses, ev);
  const SceneMarginals m = infer_scene_marginals(f.model, best, mo);
  ASSERT_EQ(soft.marginals.p.size(), m.p.size());
  for (std::size_t b = 0; b < m.p.size(); ++b)
    for (std::size_t k = 0; k < m.p[b].size(); ++k)
      EXPECT_NEAR(soft.marginals.p[b][k], m.p[b][k], 1e-12) << b << " " << k;
  const SceneGraph a = build_scene_graph(f.scene, best, m);
  const SceneGraph g = build_soft_scene_graph(f.scene, best, soft);
  ASSERT_EQ(a.edges.size(), g.edges.size());
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    EXPECT_EQ(a.edges[e].kind, g.edges[e].kind);
    EXPECT_EQ(a.edges[e].from, g.edges[e].from);
    EXPECT_EQ(a.edges[e].to, g.edges[e].to);
  }
}

TEST(SoftEvidence, ContactProbabilityIsTheGaussiansMass) {
  // The cube's height has sigma 4 mm; contact when the gap is in [-2 mm, 5 mm] (the paper's
  // tolerances), intersect below, hover above.
  const double sigma = 0.004;
  for (const double gap : {0.0, 0.003, 0.008, -0.004}) {
    const Loaded f = load(cube_on_table(gap));
    PoseFactor L = PoseFactor::Zero();
    L(5, 5) = sigma;
    const std::vector<PoseFactor> factors{L};
    MlnScenePrior prior(f.scene, f.model);
    SoftEvidenceOptions o;
    o.samples = 4000;
    o.seed = 3;
    const SoftSceneResult soft =
        soft_scene_marginals(f.scene, f.model, poses_of(f.scene), factors, {}, prior, o, {});
    const double p_contact = phi((0.005 - gap) / sigma) - phi((-0.002 - gap) / sigma);
    const double p_intersect = phi((-0.002 - gap) / sigma);
    ASSERT_EQ(soft.pairs.size(), 1u) << gap;
    EXPECT_NEAR(soft.pairs[0].contact, p_contact, 0.025) << gap;
    EXPECT_NEAR(soft.pairs[0].intersect, p_intersect, 0.025) << gap;
    // The table supports the stable cube whenever they touch.
    EXPECT_NEAR(soft.pairs[0].a_supports_b, soft.pairs[0].contact, 1e-12);
    EXPECT_LE(soft.distinct, 3u);  // contact, intersect, hover
    // Reproducible.
    const SoftSceneResult again =
        soft_scene_marginals(f.scene, f.model, poses_of(f.scene), factors, {}, prior, o, {});
    EXPECT_EQ(again.pairs[0].contact, soft.pairs[0].contact);
  }
}

TEST(SoftEvidence, PriorWeightsAreFrequencyTimesPrior) {
  const double sigma = 0.004;
  const Loaded f = load(cube_on_table(0.002));
  PoseFactor L = PoseFactor::Zero();
  L(5, 5) = sigma;
  const std::vector<PoseFactor> factors{L};
  MlnScenePrior prior(f.scene, f.model);
  SoftEvidenceOptions o;
  o.samples = 2000;
  const SoftSceneResult freq =
      soft_scene_marginals(f.scene, f.model, poses_of(f.scene), factors, {}, prior, o, {});
  o.weights = SoftWeights::Prior;
  const SoftSceneResult weighted =
      soft_scene_marginals(f.scene, f.model, poses_of(f.scene), factors, {}, prior, o, {});
  // The three scene graphs (same draws: same seed) and their priors.
  auto log_prior_at = [&](double gap) {
    const Scene s = cube_on_table(gap);
    return prior.evaluate(poses_of(s)).log_prior;
  };
  const double fc = freq.pairs[0].contact, fi = freq.pairs[0].intersect, fh = 1 - fc - fi;
  const double pc = std::exp(log_prior_at(0)), pi = std::exp(log_prior_at(-0.01)),
               ph = std::exp(log_prior_at(0.02));
  const double total = fc * pc + fi * pi + fh * ph;
  EXPECT_NEAR(weighted.pairs[0].contact, fc * pc / total, 1e-9);
  EXPECT_NEAR(weighted.pairs[0].intersect, fi * pi / total, 1e-9);
  // The hovering cube is a false estimate or hides something: its prior is lower than contact's.
  EXPECT_GT(pc, ph);
  EXPECT_GT(weighted.pairs[0].contact, fc);
}

}  // namespace
}  // namespace ksmc::scene
