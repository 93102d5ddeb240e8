# Benchmarks (Google Benchmark). Each area adds its own.
# Their inputs are the public MLN corpus, large files included (tuffy/class, smk2000, meals), which
# the repository does not hold (tests/data/corpus has the small ones): give its folder here.
set(KSMC_BENCH_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus"
    CACHE PATH "The MLN corpus folder the benchmarks read (shared/corpus layout)")
foreach(area grammar engine scene lsp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
