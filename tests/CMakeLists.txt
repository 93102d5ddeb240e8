# Tests mirror the source tree. ksmc_add_test(NAME SOURCES ... LIBS ...) registers a GoogleTest
# executable with ctest (each TEST becomes one ctest entry).
function(ksmc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  ksmc_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    KSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(area grammar engine scene cli format lsp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Nothing outside the repository is read: the CLI cases again with ../shared hidden (needs root,
# else skipped). And the installed tree / .deb work (tests/install_test.sh).
add_test(NAME repo.self_contained
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.sh $<TARGET_FILE:ksmc>)
set_tests_properties(repo.self_contained PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
add_test(NAME repo.install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(repo.install PROPERTIES TIMEOUT 600)
