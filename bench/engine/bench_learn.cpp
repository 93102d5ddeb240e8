// Weight-learning benchmarks: PLL with L-BFGS on corpus/tuffy/univ and on the synthetic smokers
// (corpus/synthetic-smokers, smk60 and smk150), from the parsed model to the learned weights.
// "setup" = building the training world, grounding it with every atom unknown and precomputing the
// PLL terms (one objective evaluation included); "learn" = setup + L-BFGS to convergence. Time per
// L-BFGS iteration = (learn - setup) / iterations (counters). Run:
// build-NAME/bench/engine/bench_learn
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "engine/learn/learn.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

const std::string kCorpus = std::string(KSMC_CORPUS_DIR) + "/";

struct Set {
  grammar::SourceManager sources;
  Model model;
  std::vector<TrainingWorld> worlds;
};

std::unique_ptr<Set> load(const std::string& mln, const std::string& db) {
  auto set = std::make_unique<Set>();
  grammar::Diagnostics diags;
  auto m = grammar::parse_mln_file(kCorpus + mln, set->sources, diags);
  auto d = grammar::parse_db_file(kCorpus + db, set->sources, diags);
  if (!m || !d) throw std::runtime_error(diags.render(set->sources));
  auto built = build_model(*m, {*d}, diags);
  if (!built) throw std::runtime_error(diags.render(set->sources));
  set->model = built->model;
  auto worlds = make_training_worlds(set->model, *m, {*d}, diags);
  if (!worlds) throw std::runtime_error(diags.render(set->sources));
  set->worlds = std::move(*worlds);
  return set;
}

const char* kFiles[][2] = {
    {"tuffy/univ/univ_prog.mln", "tuffy/univ/univ_evidence.db"},
    {"synthetic-smokers/smoking-bench.mln", "synthetic-smokers/smk60.db"},
    {"synthetic-smokers/smoking-bench.mln", "synthetic-smokers/smk150.db"},
};

void BM_PllSetup(benchmark::State& state) {
  auto set = load(kFiles[state.range(0)][0], kFiles[state.range(0)][1]);
  LearnOptions o;
  std::vector<double> w(set->model.formulas.size(), 0.0);
  for (auto _ : state) {
    grammar::Diagnostics diags;
    auto v = evaluate_objective(set->model, set->worlds, o, w, diags);
    if (!v) state.SkipWithError("objective failed");
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(kFiles[state.range(0)][1]);
}
BENCHMARK(BM_PllSetup)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_PllLearn(benchmark::State& state) {
  auto set = load(kFiles[state.range(0)][0], kFiles[state.range(0)][1]);
  LearnOptions o;
  LearnResult last;
  for (auto _ : state) {
    grammar::Diagnostics diags;
    auto r = learn_weights(set->model, set->worlds, o, diags);
    if (!r) {
      state.SkipWithError("learning failed");
      break;
    }
    last = *r;
  }
  state.counters["iterations"] = last.iterations;
  state.counters["evaluations"] = static_cast<double>(last.evaluations);
  state.counters["converged"] = last.converged ? 1 : 0;
  state.SetLabel(kFiles[state.range(0)][1]);
}
BENCHMARK(BM_PllLearn)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ksmc::engine

BENCHMARK_MAIN();
