add_library(ksmc_ground
  ground_network.cpp
  atom_table.cpp
  prepared_formula.cpp
  binding_join.cpp
  network_builder.cpp
  mutex_blocks.cpp
  grounder.cpp
  grounder_phases.cpp
  dump.cpp
)
ksmc_target_defaults(ksmc_ground)
ksmc_unity_build(ksmc_ground)
target_link_libraries(ksmc_ground PUBLIC ksmc_model PRIVATE fmt::fmt)
