# scene/datasets: synthetic labelled scenes (scene synth), their evaluation (scene eval) and the
# BOP import (scene import-bop).
add_library(ksmc_scene_datasets
  synth.cpp
  synth_layout.cpp
  synth_layout_boards.cpp
  synth_keypoints.cpp
  synth_provenance.cpp
  eval.cpp
  eval_report.cpp
  bop_import.cpp
  bop_import_read.cpp
  bop_import_results.cpp
)
add_library(ksmc::scene_datasets ALIAS ksmc_scene_datasets)
ksmc_target_defaults(ksmc_scene_datasets)
ksmc_unity_build(ksmc_scene_datasets)
target_link_libraries(ksmc_scene_datasets
  PUBLIC ksmc::scene_analysis
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
