// Grounding benchmarks: the corpus models of corpus/INDEX.md "Speed" (model and evidence read
// once, outside the timed loop), and the scene backend's case: a small table-top model grounded
// against new evidence every MCMC iteration through one engine::Grounder.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/ground/grounder.hpp"
#include "engine/model/builder.hpp"
#include "grammar/parse.hpp"

namespace {

using namespace ksmc;

const std::string kCorpus = std::string(KSMC_CORPUS_DIR) + "/";

struct Loaded {
  grammar::SourceManager sources;
  engine::BuiltModel built;
  std::vector<engine::QueryPattern> query;
  engine::Database db;
};

std::unique_ptr<Loaded> finish(std::unique_ptr<Loaded> l, std::optional<grammar::ast::MlnFile> mln,
                               std::optional<grammar::ast::DbFile> db, const std::string& query,
                               grammar::Diagnostics& diags) {
  if (!mln || !db || diags.has_errors()) throw std::runtime_error(diags.render(l->sources));
  auto built = engine::build_model(*mln, {*db}, diags);
  if (!built) throw std::runtime_error(diags.render(l->sources));
  l->built = std::move(*built);
  if (!l->built.databases.empty()) l->db = l->built.databases.front();
  auto items = grammar::parse_query_text("query", query, l->sources, diags);
  auto q = items ? engine::resolve_query(l->built.model, *items, diags) : std::nullopt;
  if (!q) throw std::runtime_error(diags.render(l->sources));
  l->query = *q;
  return l;
}

std::unique_ptr<Loaded> load(const std::string& mln, const std::string& db,
                             const std::string& query) {
  auto l = std::make_unique<Loaded>();
  grammar::Diagnostics diags;
  auto m = grammar::parse_mln_file(kCorpus + mln, l->sources, diags);
  std::optional<grammar::ast::DbFile> d =
      db.empty() ? grammar::parse_db_text("empty.db", "", l->sources, diags)
                 : grammar::parse_db_file(kCorpus + db, l->sources, diags);
  return finish(std::move(l), std::move(m), std::move(d), query, diags);
}

/// Grounds l once per iteration, through one Grounder (per-model work done once) or, with
/// fresh_grounder, through the free function engine::ground (which prepares the model each call).
void run(benchmark::State& state, const Loaded& l, const engine::GroundOptions& options,
         bool fresh_grounder = false) {
  engine::Grounder grounder(l.built.model);
  std::size_t clauses = 0, atoms = 0;
  for (auto _ : state) {
    grammar::Diagnostics diags;
    auto net = fresh_grounder ? engine::ground(l.built.model, l.db, l.query, options, diags)
                              : grounder.ground(l.db, l.query, options, diags);
    if (!net) {
      state.SkipWithError(diags.render(l.sources).c_str());
      return;
    }
    clauses = net->num_clauses();
    atoms = net->num_atoms();
    benchmark::DoNotOptimize(net);
  }
  state.counters["clauses"] = static_cast<double>(clauses);
  state.counters["atoms"] = static_cast<double>(atoms);
}

void corpus(benchmark::State& state, const char* mln, const char* db, const char* query,
            bool unconstrained = true) {
  static std::map<std::string, std::unique_ptr<Loaded>> cache;
  const std::string key = std::string(mln) + "|" + db + "|" + query;
  auto& l = cache[key];
  if (!l) l = load(mln, db, query);
  engine::GroundOptions options;
  options.include_unconstrained_query_atoms = unconstrained;
  run(state, *l, options);
}

BENCHMARK_CAPTURE(corpus, tuffy_class, "tuffy/class/prog.mln", "tuffy/class/evidence.db",
                  "category")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, test_university_big, "lomrf/Unit_Tests/TestUniversityBIG.mln",
                  "lomrf/Unit_Tests/TestUniversityEvidence_BIG.db", "AdvisedBy", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, rc1000_prog, "tuffy/rc1000/prog.mln", "tuffy/rc1000/evidence.db",
                  "category")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, rc1000_prog2, "tuffy/rc1000/rc1000_prog2.mln", "tuffy/rc1000/evidence.db",
                  "category")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, alchemy_testmln1, "alchemy/exdata/testmln1.mln", "", "R1,S1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, alchemy_testmln6, "alchemy/exdata/testmln6.mln", "", "R1,S1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, smokers_2000, "synthetic-smokers/smoking-bench.mln",
                  "synthetic-smokers/smk2000.db", "Smokes,Cancer")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, smokers_150_friends, "synthetic-smokers/smoking-bench.mln",
                  "synthetic-smokers/smk150.db", "Smokes,Cancer,Friends")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(corpus, smokers_trans_60, "synthetic-smokers/smoking-bench-trans.mln",
                  "synthetic-smokers/smk60.db", "Smokes,Cancer,Friends")
    ->Unit(benchmark::kMillisecond);

/// rules/tabletop.mln with a 7-object scene and the table: a stack of three, a pair side by
/// side, one object hovering, one intersecting another.
void tabletop_scene(benchmark::State& state, bool fresh_grounder) {
  static std::unique_ptr<Loaded> l;
  if (!l) {
    l = std::make_unique<Loaded>();
    grammar::Diagnostics diags;
    auto m = grammar::parse_mln_file(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln",
                                     l->sources, diags);
    const std::string db =
        "table(T)\nstable(T)\nstable(O1)\nstable(O2)\nstable(O3)\nstable(O4)\nstable(O5)\n"
        "contact(O1,T)\ncontact(T,O1)\ncontact(O2,O1)\ncontact(O1,O2)\ncontact(O3,O2)\n"
        "contact(O2,O3)\ncontact(O4,T)\ncontact(T,O4)\ncontact(O5,T)\ncontact(T,O5)\n"
        "contact(O4,O5)\ncontact(O5,O4)\nintersect(O6,O7)\nintersect(O7,O6)\nhover(O6)\n"
        "higher(O1,T)\nhigher(O2,O1)\nhigher(O2,T)\nhigher(O3,O2)\nhigher(O3,O1)\nhigher(O3,T)\n"
        "higher(O4,T)\nhigher(O5,T)\nhigher(O6,T)\nhigher(O7,T)\nhigher(O6,O7)\n";
    auto d = grammar::parse_db_text("scene.db", db, l->sources, diags);
    l = finish(std::move(l), std::move(m), std::move(d), "supportive,supported,hidden,false",
               diags);
  }
  run(state, *l, engine::GroundOptions{}, fresh_grounder);
}
BENCHMARK_CAPTURE(tabletop_scene, grounder, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(tabletop_scene, free_function, true)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
