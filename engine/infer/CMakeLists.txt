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
)
ksmc_target_defaults(ksmc_infer)
target_link_libraries(ksmc_infer PUBLIC ksmc_ground Threads::Threads)
# Exact MAP as an integer program: GLPK (Debian libglpk-dev).
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
target_include_directories(ksmc_infer SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(ksmc_infer PRIVATE ${GLPK_LIBRARY})
