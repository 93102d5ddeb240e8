# Benchmarks (Google Benchmark). Each area adds its own.
foreach(area grammar engine scene lsp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
