# Parser benchmarks: the 2.4 MB meals model (ProbCog/pracmln), a large Tuffy evidence file,
# and a small model. Run: build-NAME/bench/grammar/bench_grammar
add_executable(bench_grammar parse_bench.cpp)
ksmc_target_defaults(bench_grammar)
target_link_libraries(bench_grammar PRIVATE ksmc::grammar benchmark::benchmark)
target_compile_definitions(bench_grammar PRIVATE
  KSMC_CORPUS_DIR="${KSMC_BENCH_CORPUS_DIR}")
