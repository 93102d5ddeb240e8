// DDMCMC benchmarks. The paper reports 2.18 s per iteration (68.8 % MLN reasoning, 31.2 % MCMC)
// on an Intel i7; targets here: one iteration of a 7-object, 100-keypoint, 20-candidate scene
// under 2 ms, and the whole Fig. 1 analysis (marginals included) under 100 ms.
#include <benchmark/benchmark.h>

#include "scene/analysis/analyze.hpp"
#include "scene/model/io.hpp"
#include "tests/scene/synthetic_scene.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

SceneModel load_rules(const Scene& scene) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(kRoot + "/rules/tabletop.mln", scene, sources, diags);
  if (!sm) throw std::runtime_error("rules/tabletop.mln did not load");
  return std::move(*sm);
}

/// Seven boxes: five on the table, one stacked, one hovering; 100 keypoints each, poses
/// perturbed by 2 deg / 4 mm.
Scene seven_objects() {
  Scene s;
  s.camera = testing::test_camera();
  s.table = testing::test_table();
  std::mt19937_64 rng(3);
  const Eigen::Vector3d h(0.03, 0.03, 0.04);
  for (int k = 0; k < 5; ++k)
    testing::add_object(s, std::to_string(k + 1), h,
                        testing::make_pose({-0.24 + 0.12 * k, 0, 0.04}), 100, 1.0, rng);
  testing::add_object(s, "6", h, testing::make_pose({-0.24, 0, 0.12}), 100, 1.0, rng);
  testing::add_object(s, "7", h, testing::make_pose({0.0, 0, 0.15}), 100, 1.0, rng);
  testing::perturb_poses(s, 0.035, 0.004, 4);
  return s;
}

void BM_DdmcmcIteration(benchmark::State& state) {
  const Scene s = seven_objects();
  const SceneModel sm = load_rules(s);
  const Likelihood lik(s);
  DdmcmcOptions opt;
  opt.iterations = static_cast<std::uint32_t>(state.range(0));
  opt.candidates = 20;
  opt.moves = state.range(1) ? MoveMode::Joint : MoveMode::PerObject;
  for (auto _ : state) {
    MlnScenePrior prior(s, sm);  // a fresh cache every run: grounding cost included
    auto r = run_ddmcmc(s, lik, prior, opt);
    benchmark::DoNotOptimize(r.best.log_likelihood);
  }
  // Seconds per MH iteration: the chain's time divided by its iterations (printed with SI
  // prefixes, e.g. 78u = 78 microseconds).
  state.counters["per_mh_iteration"] = benchmark::Counter(
      static_cast<double>(opt.iterations),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DdmcmcIteration)
    ->Args({120, 0})
    ->Args({120, 1})
    ->ArgNames({"iterations", "joint"})
    ->Unit(benchmark::kMillisecond);

void BM_AnalyzeFig1(benchmark::State& state) {
  const Scene s = load_scene(kRoot + "/examples/scenes/fig1.scene.json");
  const SceneModel sm = load_rules(s);
  AnalyzeOptions opt;
  if (state.range(0) == 1) opt.marginals.method = QueryMethod::McSat;
  for (auto _ : state) {
    auto a = analyze_scene(s, sm, opt);
    benchmark::DoNotOptimize(a.marginals.p);
  }
}
BENCHMARK(BM_AnalyzeFig1)->Arg(0)->Arg(1)->ArgName("mcsat")->Unit(benchmark::kMillisecond);

/// The likelihood of one object with 100 keypoints (the inner loop).
void BM_ObjectLikelihood(benchmark::State& state) {
  const Scene s = seven_objects();
  const Likelihood lik(s);
  for (auto _ : state)
    benchmark::DoNotOptimize(lik.object_log_likelihood(0, s.objects[0].pose_table));
}
BENCHMARK(BM_ObjectLikelihood);

}  // namespace
}  // namespace ksmc::scene
