# Language server latency and memory (docs/editing.md, bench/RESULTS.md):
#   bench_lsp [MEALS.mln]
add_executable(bench_lsp lsp_bench.cpp)
ksmc_target_defaults(bench_lsp)
target_link_libraries(bench_lsp PRIVATE ksmc::lsp)
