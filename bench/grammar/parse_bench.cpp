// Parse speed of the grammars on corpus files. The meals model (2.4 MB, 19,591 formulas) is the
// parser stress case of the corpus (INDEX.md #23); target: well under 0.5 s.
//   bench_grammar [--benchmark_filter=Meals]
// Peak memory: /usr/bin/time -v bench_grammar --benchmark_filter=Meals (Maximum resident set).

#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "grammar/parse.hpp"

namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::string(KSMC_CORPUS_DIR) + "/" + rel, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read corpus file " + rel);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void mln(benchmark::State& state, const std::string& rel, ksmc::grammar::Dialect dialect) {
  const std::string text = read(rel);
  std::size_t statements = 0;
  for (auto _ : state) {
    ksmc::grammar::SourceManager sources;
    ksmc::grammar::Diagnostics diags;
    ksmc::grammar::ParseOptions options;
    options.dialect = dialect;
    auto file = ksmc::grammar::parse_mln_text(rel, text, sources, diags, options);
    if (!file || diags.has_errors()) state.SkipWithError("parse errors");
    statements = file ? file->statements.size() : 0;
    benchmark::DoNotOptimize(file);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["statements"] = static_cast<double>(statements);
}

void db(benchmark::State& state, const std::string& rel) {
  const std::string text = read(rel);
  std::size_t atoms = 0;
  for (auto _ : state) {
    ksmc::grammar::SourceManager sources;
    ksmc::grammar::Diagnostics diags;
    auto file = ksmc::grammar::parse_db_text(rel, text, sources, diags);
    if (!file || diags.has_errors()) state.SkipWithError("parse errors");
    atoms = 0;
    if (file) {
      for (const auto& d : file->databases) atoms += d.atoms.size();
    }
    benchmark::DoNotOptimize(file);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["atoms"] = static_cast<double>(atoms);
}

void BM_MealsMln(benchmark::State& s) {
  mln(s, "probcog/meals/meals_any_for.mln", ksmc::grammar::Dialect::Pracmln);
}
void BM_ObjectRecognitionMln(benchmark::State& s) {
  mln(s, "pracmln/object-recognition/mlns/learnt.cll.scenes-new-object-detection.mln",
      ksmc::grammar::Dialect::Pracmln);
}
void BM_UnivMln(benchmark::State& s) {
  mln(s, "alchemy/univ_cwinsor/univ.mln", ksmc::grammar::Dialect::Alchemy);
}
void BM_TuffyClassEvidenceDb(benchmark::State& s) { db(s, "tuffy/class/evidence.db"); }

BENCHMARK(BM_MealsMln)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObjectRecognitionMln)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UnivMln)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TuffyClassEvidenceDb)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
