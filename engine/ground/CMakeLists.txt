add_library(ksmc_ground
  ground_network.cpp
)
ksmc_target_defaults(ksmc_ground)
target_link_libraries(ksmc_ground PUBLIC ksmc_model)
