// Tests of the evaluation metrics (scene/datasets/eval.hpp) on hand-built decision sets, and of the
// plot.
#include "scene/datasets/eval.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/datasets/eval_report.hpp"
#include "scene/datasets/synth.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/render/plot.hpp"

namespace ksmc::scene {
namespace {

// Three objects: 1 has a hidden object under it, 2 is a false estimate, 3 is neither.
SceneTruth truth3() {
  SceneTruth t;
  t.ids = {"1", "2", "3"};
  t.is_hidden = {true, false, false};
  t.is_false = {false, true, false};
  t.support = {{"T", "3"}};
  t.notes = {"rested on a removed box", "false estimate in 3", "stands on the table"};
  return t;
}

ObjectDecision dec(Decision hidden, Decision false_estimate) {
  ObjectDecision d;
  d.hidden_below = hidden;
  d.false_estimate = false_estimate;
  d.p_hidden = hidden == Decision::Yes ? 0.8 : hidden == Decision::No ? 0.2 : 0.5;
  d.p_false = false_estimate == Decision::Yes ? 0.9 : false_estimate == Decision::No ? 0.1 : 0.5;
  return d;
}

constexpr Decision Y = Decision::Yes, N = Decision::No, U = Decision::Undecided;

EvalRun perfect(std::uint64_t seed) {
  EvalRun r;
  r.seed = seed;
  r.objects = {dec(Y, N), dec(N, Y), dec(N, N)};
  r.support = {{"T", "3"}};
  return r;
}

TEST(Eval, PerfectRunsScoreOne) {
  SceneEval s{"a", truth3(), {perfect(1), perfect(2)}};
  EXPECT_TRUE(run_correct(s.truth, s.runs[0]));
  EXPECT_TRUE(scene_stable(s));
  EXPECT_TRUE(run_mistakes(s, s.runs[0]).empty());
  const EvalSummary sum = summarize({s});
  EXPECT_EQ(sum.scenes, 1u);
  EXPECT_EQ(sum.runs, 2u);
  EXPECT_EQ(sum.repeats, 2u);
  EXPECT_EQ(sum.hidden.truth_yes, 2u);
  EXPECT_DOUBLE_EQ(sum.hidden.recall(), 1.0);
  EXPECT_DOUBLE_EQ(sum.hidden.precision(), 1.0);
  EXPECT_DOUBLE_EQ(sum.false_estimate.recall(), 1.0);
  EXPECT_EQ(sum.support_truth, 2u);
  EXPECT_EQ(sum.support_missing + sum.support_extra, 0u);
  EXPECT_EQ(sum.correct_scenes, 1u);
  EXPECT_DOUBLE_EQ(sum.stability(), 1.0);
}

TEST(Eval, MissesAlarmsAndUndecidedAreCountedApart) {
  EvalRun bad = perfect(2);
  bad.objects = {dec(U, N), dec(N, N), dec(Y, U)};  // hidden(1) undecided, false(2) missed,
                                                    // hidden(3) alarm, false(3) undecided
  bad.support = {{"T", "1"}};                       // T->3 missing, T->1 extra
  SceneEval s{"b", truth3(), {perfect(1), bad}};
  EXPECT_FALSE(run_correct(s.truth, bad));
  EXPECT_FALSE(scene_stable(s));
  const EvalSummary sum = summarize({s});
  EXPECT_EQ(sum.hidden.truth_yes, 2u);
  EXPECT_EQ(sum.hidden.yes_on_yes, 1u);
  EXPECT_EQ(sum.hidden.undecided_on_yes, 1u);
  EXPECT_EQ(sum.hidden.yes_on_no, 1u);
  EXPECT_DOUBLE_EQ(sum.hidden.recall(), 0.5);
  EXPECT_DOUBLE_EQ(sum.hidden.precision(), 0.5);
  EXPECT_EQ(sum.false_estimate.no_on_yes, 1u);
  EXPECT_EQ(sum.false_estimate.undecided_on_no, 1u);
  EXPECT_EQ(sum.false_estimate.yes_on_no, 0u);
  EXPECT_DOUBLE_EQ(sum.false_estimate.recall(), 0.5);
  EXPECT_DOUBLE_EQ(sum.false_estimate.precision(), 1.0);
  EXPECT_EQ(sum.support_missing, 1u);
  EXPECT_EQ(sum.support_extra, 1u);
  EXPECT_EQ(sum.correct_runs, 1u);
  EXPECT_EQ(sum.correct_scenes, 0u);
  EXPECT_EQ(sum.stable_scenes, 0u);
  const auto m = run_mistakes(s, bad);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m[0].substr(0, m[0].find(" [")), "hidden(1) = 0.50 undecided, truth yes (missed)");
  EXPECT_NE(m[0].find("rested on a removed box"), std::string::npos);
  EXPECT_EQ(m[1].substr(0, m[1].find(" [")), "false(2) = 0.10 no, truth yes (missed)");
  EXPECT_EQ(m[2].substr(0, m[2].find(" [")), "hidden(3) = 0.80 yes, truth no (false alarm)");
  EXPECT_EQ(m[3], "support T -> 3 missing");
  EXPECT_EQ(m[4], "support T -> 1 extra");
  const std::string text = format_eval_mistakes({s});
  EXPECT_NE(text.find("1 of 2 runs: support T -> 1 extra"), std::string::npos);
}

TEST(Eval, UndecidedOnAnUnlabelledObjectIsNoAlarmAndStillCorrect) {
  EvalRun r = perfect(1);
  r.objects[2] = dec(N, U);
  SceneEval s{"c", truth3(), {r}};
  EXPECT_TRUE(run_correct(s.truth, r));
  const EvalSummary sum = summarize({s});
  EXPECT_EQ(sum.false_estimate.yes_on_no, 0u);
  EXPECT_EQ(sum.false_estimate.undecided_on_no, 1u);
  EXPECT_EQ(sum.correct_scenes, 1u);
}

TEST(Eval, FailedRunsCountAsUnknownAndNoDecisionGivesNoPrecision) {
  EvalRun failed;
  failed.seed = 1;
  failed.error = "no pose hypothesis satisfies the hard rules";
  failed.objects.assign(3, ObjectDecision{});
  SceneEval s{"d", truth3(), {failed}};
  const EvalSummary sum = summarize({s});
  EXPECT_EQ(sum.failed_runs, 1u);
  EXPECT_EQ(sum.hidden.unknown_on_yes, 1u);
  EXPECT_TRUE(std::isnan(sum.hidden.precision()));
  EXPECT_DOUBLE_EQ(sum.hidden.recall(), 0.0);
  EXPECT_EQ(run_mistakes(s, failed).at(0).rfind("analysis failed", 0), 0u);
}

TEST(Eval, TruthFromTheSceneFile) {
  Scene sc;
  SceneObject o;
  o.id = "1";
  sc.objects.push_back(o);
  o.id = "2";
  sc.objects.push_back(o);
  EXPECT_THROW((void)scene_truth(sc), std::invalid_argument);
  sc.ground_truth = GroundTruth{{"2"}, {}, {{"T", "1"}}};
  const SceneTruth t = scene_truth(sc);
  EXPECT_EQ(t.is_false, (std::vector<bool>{false, true}));
  EXPECT_EQ(t.is_hidden, (std::vector<bool>{false, false}));
  sc.ground_truth->hidden_ids = {"9"};
  EXPECT_THROW((void)scene_truth(sc), std::invalid_argument);
}

// End to end on generated scenes: the rules of the paper decide every label right on the true
// poses (the labels are what the geometry makes true), and the analysis runs on the measured ones.
TEST(Eval, SynthScenesAtTheirTruePosesAreDecidedRight) {
  const SynthOptions synth;
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const Scene sc = synth_scene(synth, 11, i).scene;
    grammar::SourceManager sources;
    grammar::Diagnostics diags;
    auto model =
        load_scene_rules(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln", sc, sources, diags);
    ASSERT_TRUE(model.has_value()) << diags.render(sources);
    EvalOptions o;
    o.poses = EvalPoses::True;
    const SceneEval e = evaluate_scene("s", sc, *model, o);
    ASSERT_EQ(e.truth.true_poses.size(), sc.objects.size());
    EXPECT_TRUE(run_correct(e.truth, e.runs.at(0))) << run_mistakes(e, e.runs[0]).front();
    labelled += sc.ground_truth->hidden_ids.size() + sc.ground_truth->false_ids.size();
    o.poses = EvalPoses::Best;
    o.repeats = 2;
    o.analyze.ddmcmc.iterations = 10;
    const SceneEval b = evaluate_scene("s", sc, *model, o);
    ASSERT_EQ(b.runs.size(), 2u);
    EXPECT_EQ(b.runs[1].seed, 2u);
    EXPECT_TRUE(b.runs[0].error.empty()) << b.runs[0].error;
    for (const ObjectDecision& d : b.runs[0].objects)
      EXPECT_NE(d.false_estimate, Decision::Unknown);
  }
  EXPECT_GE(labelled, 4u);
}

// --max-seconds of scene eval: a bound on each run's analysis; a chain stopped at once still
// gives decisions (at its best state so far, the measured poses).
TEST(Eval, TimeBoundPerRun) {
  EvalOptions o;
  o.max_seconds_per_run = -1;
  EXPECT_EQ(o.validate(), "max_seconds_per_run: must be a non-negative number");
  o.max_seconds_per_run = 1e-9;
  EXPECT_EQ(o.validate(), "");
  const Scene sc = synth_scene(SynthOptions{}, 11, 0).scene;
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto model =
      load_scene_rules(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln", sc, sources, diags);
  ASSERT_TRUE(model.has_value()) << diags.render(sources);
  o.analyze.ddmcmc.iterations = 100000;
  o.analyze.ddmcmc.min_sweeps = 0;
  const SceneEval e = evaluate_scene("s", sc, *model, o);
  ASSERT_EQ(e.runs.size(), 1u);
  EXPECT_TRUE(e.runs[0].error.empty()) << e.runs[0].error;
  EXPECT_LT(e.runs[0].seconds, 5.0);  // 100000 iterations would take minutes
  for (const ObjectDecision& d : e.runs[0].objects) EXPECT_NE(d.false_estimate, Decision::Unknown);
}

TEST(Plot, EncodesAPngAndRejectsBadInput) {
  LinePlot p;
  p.x = {0, 1, 2, 4, 8};
  p.series = {{"recall", {1, 1, 0.9, 0.7, std::nan("")}}, {"precision", {1, 1, 1, 0.8, 0.5}}};
  const auto png = plot_png(p);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png[2], 'N');
  EXPECT_EQ(png[3], 'G');
  p.x = {0, 0, 1, 2, 3};
  EXPECT_THROW((void)plot_png(p), std::invalid_argument);
  p.x = {0, 1};
  EXPECT_NE(p.validate().find("one value per x"), std::string::npos);
}

}  // namespace
}  // namespace ksmc::scene
