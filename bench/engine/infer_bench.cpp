// Inference benchmarks: MC-SAT and Gibbs on the corpus speed models (grounded once, outside the
// timed loop), the table-top rules on a 10-object scene, exact log partition of a scene, and
// chains/threads scaling. Counters: samples/s, atoms, clauses.
//   build-NAME/bench/engine/bench_infer --benchmark_filter=smokers
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/ground/grounder.hpp"
#include "engine/infer/inference.hpp"
#include "engine/model/builder.hpp"
#include "grammar/parse.hpp"

namespace {

using namespace ksmc;

const std::string kCorpus = std::string(KSMC_CORPUS_DIR) + "/";

struct Grounded {
  grammar::SourceManager sources;
  engine::BuiltModel built;
  std::optional<engine::GroundNetwork> net;
};

std::unique_ptr<Grounded> ground(const std::string& mln_path, const std::string& db_path,
                                 const std::string& db_text, const std::string& query) {
  auto g = std::make_unique<Grounded>();
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_file(mln_path, g->sources, diags);
  auto db = db_path.empty() ? grammar::parse_db_text("scene.db", db_text, g->sources, diags)
                            : grammar::parse_db_file(db_path, g->sources, diags);
  if (!mln || !db || diags.has_errors()) throw std::runtime_error(diags.render(g->sources));
  auto built = engine::build_model(*mln, {*db}, diags);
  if (!built) throw std::runtime_error(diags.render(g->sources));
  g->built = std::move(*built);
  auto items = grammar::parse_query_text("query", query, g->sources, diags);
  auto q = items ? engine::resolve_query(g->built.model, *items, diags) : std::nullopt;
  if (!q) throw std::runtime_error(diags.render(g->sources));
  engine::Database world;
  if (!g->built.databases.empty()) world = g->built.databases.front();
  g->net = engine::ground(g->built.model, world, *q, engine::GroundOptions{}, diags);
  if (!g->net) throw std::runtime_error(diags.render(g->sources));
  return g;
}

const engine::GroundNetwork& corpus_net(const std::string& mln, const std::string& db,
                                        const std::string& query) {
  static std::map<std::string, std::unique_ptr<Grounded>> cache;
  auto& g = cache[mln + "|" + db + "|" + query];
  if (!g) g = ground(kCorpus + mln, kCorpus + db, "", query);
  return *g->net;
}

void counters(benchmark::State& state, const engine::GroundNetwork& net, std::uint64_t samples) {
  state.counters["atoms"] = static_cast<double>(net.num_atoms());
  state.counters["clauses"] = static_cast<double>(net.num_clauses());
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

/// 1,000 MC-SAT samples (100 burn-in), other options default; arg 0 = exact_below_bits (0 samples
/// every component, the default 12 solves the small ones exactly).
void mcsat_corpus(benchmark::State& state, const char* mln, const char* db, const char* query) {
  const engine::GroundNetwork& net = corpus_net(mln, db, query);
  engine::McSatOptions o;
  o.sampler.samples = 1000;  // fixed: the default is the automatic stop
  o.sampler.exact_below_bits = static_cast<std::uint32_t>(state.range(0));
  std::uint64_t samples = 0;
  for (auto _ : state) {
    engine::InferenceResult r = engine::infer_mcsat(net, o);
    samples += r.samples;
    benchmark::DoNotOptimize(r.marginals.data());
  }
  counters(state, net, samples);
}

#define KSMC_MCSAT(name, mln, db, query)                \
  BENCHMARK_CAPTURE(mcsat_corpus, name, mln, db, query) \
      ->Arg(0)                                          \
      ->Arg(12)                                         \
      ->Unit(benchmark::kMillisecond)                   \
      ->Iterations(1)

KSMC_MCSAT(smokers_2000, "synthetic-smokers/smoking-bench.mln", "synthetic-smokers/smk2000.db",
           "Smokes,Cancer");
KSMC_MCSAT(smokers_150_friends, "synthetic-smokers/smoking-bench.mln",
           "synthetic-smokers/smk150.db", "Smokes,Cancer,Friends");
KSMC_MCSAT(smokers_trans_60, "synthetic-smokers/smoking-bench-trans.mln",
           "synthetic-smokers/smk60.db", "Smokes,Cancer,Friends");
KSMC_MCSAT(tuffy_rc1000_prog2, "tuffy/rc1000/rc1000_prog2.mln", "tuffy/rc1000/evidence.db",
           "category");
KSMC_MCSAT(tuffy_class, "tuffy/class/prog.mln", "tuffy/class/evidence.db", "category");

/// rc1000's prog.mln: unit propagation over its 439,182 hard clauses finds that the evidence
/// contradicts them; the time to that error (plan and propagation).
void rc1000_hard_conflict(benchmark::State& state) {
  const engine::GroundNetwork& net =
      corpus_net("tuffy/rc1000/prog.mln", "tuffy/rc1000/evidence.db", "category");
  engine::McSatOptions o;
  o.sampler.samples = 1000;
  for (auto _ : state) {
    try {
      engine::infer_mcsat(net, o);
      state.SkipWithError("expected a hard conflict");
    } catch (const engine::HardConflictError&) {
    }
  }
  state.counters["clauses"] = static_cast<double>(net.num_clauses());
}
BENCHMARK(rc1000_hard_conflict)->Unit(benchmark::kMillisecond);

/// A 10-object scene for rules/tabletop.mln: two stacks of three, a pair side by side, a
/// hovering object and an intersecting one, on the table T.
const engine::GroundNetwork& tabletop10() {
  static std::unique_ptr<Grounded> g;
  if (!g) {
    std::string db = "table(T)\nstable(T)\n";
    for (int i = 1; i <= 8; ++i) db += "stable(O" + std::to_string(i) + ")\n";
    auto pair = [&](const std::string& a, const std::string& b) {
      db += "contact(" + a + "," + b + ")\ncontact(" + b + "," + a + ")\n";
    };
    pair("O1", "T");
    pair("O2", "O1");
    pair("O3", "O2");
    pair("O4", "T");
    pair("O5", "O4");
    pair("O6", "O5");
    pair("O7", "T");
    pair("O8", "T");
    pair("O7", "O8");
    db += "intersect(O9,O10)\nintersect(O10,O9)\nhover(O9)\n";
    const char* higher[][2] = {{"O1", "T"},  {"O2", "O1"}, {"O3", "O2"}, {"O4", "T"},
                               {"O5", "O4"}, {"O6", "O5"}, {"O7", "T"},  {"O8", "T"},
                               {"O9", "T"},  {"O10", "T"}, {"O9", "O10"}};
    for (auto& h : higher) db += std::string("higher(") + h[0] + "," + h[1] + ")\n";
    g = ground(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln", "", db,
               "supportive,supported,hidden,false");
  }
  return *g->net;
}

/// 10,000 MC-SAT samples on the table-top scene with every component sampled (arg 0) or the
/// default hybrid (arg 12).
void tabletop_mcsat(benchmark::State& state) {
  const engine::GroundNetwork& net = tabletop10();
  engine::McSatOptions o;
  o.sampler.samples = 10000;
  o.sampler.exact_below_bits = static_cast<std::uint32_t>(state.range(0));
  std::uint64_t samples = 0;
  for (auto _ : state) {
    engine::InferenceResult r = engine::infer_mcsat(net, o);
    samples += r.samples;
    benchmark::DoNotOptimize(r.marginals.data());
  }
  counters(state, net, samples);
}
BENCHMARK(tabletop_mcsat)->Arg(0)->Arg(12)->Unit(benchmark::kMillisecond);

/// The scene prior: log partition function of the 10-object scene, exact per component.
void tabletop_log_partition(benchmark::State& state) {
  const engine::GroundNetwork& net = tabletop10();
  for (auto _ : state) benchmark::DoNotOptimize(engine::log_partition_exact(net));
  state.counters["atoms"] = static_cast<double>(net.num_atoms());
  state.counters["components"] = static_cast<double>(net.num_components());
}
BENCHMARK(tabletop_log_partition)->Unit(benchmark::kMicrosecond);

/// Chains and threads: 4 chains of 1,000 samples on smk2000 with 1 or 2 threads.
void chains_threads(benchmark::State& state) {
  const engine::GroundNetwork& net = corpus_net("synthetic-smokers/smoking-bench.mln",
                                                "synthetic-smokers/smk2000.db", "Smokes,Cancer");
  engine::McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.samples = 1000;
  o.sampler.chains = 4;
  o.sampler.threads = static_cast<std::uint32_t>(state.range(0));
  std::uint64_t samples = 0;
  for (auto _ : state) {
    engine::InferenceResult r = engine::infer_mcsat(net, o);
    samples += r.samples;
  }
  counters(state, net, samples);
}
BENCHMARK(chains_threads)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

/// Gibbs, 1,000 sweeps, every component sampled.
void gibbs_smokers(benchmark::State& state) {
  const engine::GroundNetwork& net = corpus_net("synthetic-smokers/smoking-bench.mln",
                                                "synthetic-smokers/smk2000.db", "Smokes,Cancer");
  engine::GibbsOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.samples = 1000;
  std::uint64_t samples = 0;
  for (auto _ : state) samples += engine::infer_gibbs(net, o).samples;
  counters(state, net, samples);
}
BENCHMARK(gibbs_smokers)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
