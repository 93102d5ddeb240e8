# Scene benchmarks (Google Benchmark). One executable, bench_scene; append sources below.
add_executable(bench_scene
  evidence_bench.cpp
  ddmcmc_bench.cpp
  sensors_bench.cpp
)
ksmc_target_defaults(bench_scene)
target_link_libraries(bench_scene PRIVATE ksmc::scene benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_scene PRIVATE KSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
