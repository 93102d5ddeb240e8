# Engine benchmarks (Google Benchmark). Run: build-NAME/bench/engine/bench_ground
# Whole-command timings (reading included): bench/ground.sh build-NAME/cli/ksmc
add_executable(bench_ground ground_bench.cpp)
ksmc_target_defaults(bench_ground)
target_link_libraries(bench_ground PRIVATE ksmc_ground ksmc_model ksmc::grammar benchmark::benchmark)
target_compile_definitions(bench_ground PRIVATE
  KSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KSMC_CORPUS_DIR="${KSMC_BENCH_CORPUS_DIR}")

# Inference benchmarks. Run: build-NAME/bench/engine/bench_infer
add_executable(bench_infer infer_bench.cpp)
ksmc_target_defaults(bench_infer)
target_link_libraries(bench_infer PRIVATE ksmc_infer ksmc_ground ksmc_model ksmc::grammar
                      benchmark::benchmark)
target_compile_definitions(bench_infer PRIVATE
  KSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KSMC_CORPUS_DIR="${KSMC_BENCH_CORPUS_DIR}")

# Weight-learning benchmarks. Run: build-NAME/bench/engine/bench_learn
add_executable(bench_learn bench_learn.cpp)
ksmc_target_defaults(bench_learn)
target_link_libraries(bench_learn PRIVATE ksmc_learn ksmc::grammar benchmark::benchmark)
target_compile_definitions(bench_learn PRIVATE
  KSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KSMC_CORPUS_DIR="${KSMC_BENCH_CORPUS_DIR}")
