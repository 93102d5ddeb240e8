# scene: scene files, geometry, evidence (FCL), likelihood, DDMCMC, scene graph.
# (INTERFACE until the first scene sources land.)
add_library(ksmc_scene INTERFACE)
add_library(ksmc::scene ALIAS ksmc_scene)
target_link_libraries(ksmc_scene INTERFACE ksmc::engine Eigen3::Eigen)
