# The ksmc executable. One file per subcommand; shared plumbing in common/load.
add_library(ksmc_cli STATIC
  common.cpp
  load.cpp
  ground_setup.cpp
  alchemy_flags.cpp
  check_command.cpp
  ground_command.cpp
  infer_command.cpp
  infer_output.cpp
  learn_command.cpp
  scene_command.cpp
  evidence_flags.cpp
  scene_analyze_command.cpp
  scene_synth_command.cpp
  scene_eval_command.cpp
  scene_import_bop_command.cpp
  fmt_command.cpp
  lsp_command.cpp
)
ksmc_target_defaults(ksmc_cli)
target_link_libraries(ksmc_cli PUBLIC ksmc::engine ksmc::scene CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json)
target_link_libraries(ksmc_cli PUBLIC ksmc::format ksmc::lsp)

add_executable(ksmc main.cpp)
ksmc_target_defaults(ksmc)
target_link_libraries(ksmc PRIVATE ksmc_cli)
