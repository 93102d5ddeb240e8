# scene/evidence: the scene predicates from box geometry (cross-checked with FCL) and the binding
# of a rules file to them.
add_library(ksmc_scene_evidence
  fcl_box.cpp
  evidence.cpp
  rules.cpp
)
add_library(ksmc::scene_evidence ALIAS ksmc_scene_evidence)
ksmc_target_defaults(ksmc_scene_evidence)
ksmc_unity_build(ksmc_scene_evidence)
target_link_libraries(ksmc_scene_evidence
  PUBLIC ksmc::scene_model ksmc::engine
  PRIVATE fcl fmt::fmt)
