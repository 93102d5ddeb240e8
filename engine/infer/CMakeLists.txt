# engine/infer: exact enumeration, MC-SAT, Gibbs, MaxWalkSAT on a const GroundNetwork.
add_library(ksmc_infer
  chains.cpp
  conditionals.cpp
  exact.cpp
  exact_component.cpp
  gibbs.cpp
  hard_init.cpp
  map_ilp.cpp
  maxwalksat.cpp
  mcsat.cpp
  options.cpp
  plan.cpp
  propagate.cpp
  sample_sat.cpp
  sampler.cpp
  tie_groups.cpp
  variables.cpp
  world_state.cpp
  glpk_api.cpp
)
ksmc_target_defaults(ksmc_infer)
ksmc_unity_build(ksmc_infer)
# The samplers' inner loops at -O3 (vectorised and unrolled loops): 1,000 MC-SAT samples of smk2000
# take about 19 % less time than at -O2, with the same results (bench/RESULTS.md, session 6).
target_compile_options(ksmc_infer PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
target_link_libraries(ksmc_infer PUBLIC ksmc_ground Threads::Threads)
# Exact MAP as an integer program: GLPK (Debian libglpk-dev).
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
# Not linked: engine/infer/glpk_api.cpp loads it by its soname when an exact MAP runs, so the
# other commands do not load GLPK and its six libraries at start (docs/startup.md).
target_include_directories(ksmc_infer SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
get_filename_component(_glpk_real ${GLPK_LIBRARY} REALPATH)
execute_process(COMMAND objdump -p ${_glpk_real} OUTPUT_VARIABLE _glpk_dyn ERROR_QUIET)
string(REGEX MATCH "SONAME +([^ \n]+)" _glpk_soname_line "${_glpk_dyn}")
set(KSMC_GLPK_SONAME "${CMAKE_MATCH_1}")
if(NOT KSMC_GLPK_SONAME)
  set(KSMC_GLPK_SONAME libglpk.so.40)
endif()
set(KSMC_GLPK_SONAME ${KSMC_GLPK_SONAME} CACHE INTERNAL "GLPK's soname, for the package's Depends")
set_source_files_properties(glpk_api.cpp PROPERTIES
                            COMPILE_DEFINITIONS KSMC_GLPK_SONAME="${KSMC_GLPK_SONAME}")
target_link_libraries(ksmc_infer PRIVATE ${CMAKE_DL_LIBS})
