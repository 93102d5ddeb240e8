# Two executables (docs/startup.md): ksmc holds the MLN commands and links only grammar + engine;
# `ksmc scene ...` runs ksmc-scene (cli/scene_dispatch.cpp), which links the scene libraries
# (OpenCV, FCL, Graphviz). One file per subcommand; shared plumbing in common/load/run_app.

# The version and commit (`git describe --always --dirty` at configure time).
find_package(Git QUIET)
set(KSMC_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _describe
                  RESULT_VARIABLE _git_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_result EQUAL 0 AND _describe)
    set(KSMC_GIT_COMMIT "${_describe}")
  endif()
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.hpp @ONLY)

# The MLN commands (and the plumbing the scene commands share).
add_library(ksmc_cli STATIC
  common.cpp
  load.cpp
  dialect_option.cpp
  ground_setup.cpp
  grounding_flags.cpp
  alchemy_flags.cpp
  run_app.cpp
  check_command.cpp
  ground_command.cpp
  infer_command.cpp
  infer_output.cpp
  learn_command.cpp
  fmt_command.cpp
  lsp_command.cpp
)
ksmc_target_defaults(ksmc_cli)
set_source_files_properties(run_app.cpp PROPERTIES
                            INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Eigen and nlohmann/json are header-only (no run-time library): the same compile flags as the
# scene commands' files, so that one compiled object serves both (ccache).
target_link_libraries(ksmc_cli PUBLIC ksmc::engine CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json Eigen3::Eigen)
target_link_libraries(ksmc_cli PUBLIC ksmc::format ksmc::lsp)
# CLI11 (header-only, 114,000 lines preprocessed) was half the compile time of every command's
# file: it is compiled once per library as a precompiled header (docs/startup.md "Build time").
target_precompile_headers(ksmc_cli PRIVATE <CLI/CLI.hpp>)

# The scene commands.
add_library(ksmc_cli_scene STATIC
  scene_command.cpp
  evidence_flags.cpp
  scene_analyze_command.cpp
  scene_synth_command.cpp
  scene_eval_command.cpp
  scene_import_bop_command.cpp
)
ksmc_target_defaults(ksmc_cli_scene)
target_link_libraries(ksmc_cli_scene PUBLIC ksmc_cli ksmc::scene nlohmann_json::nlohmann_json)
target_precompile_headers(ksmc_cli_scene PRIVATE <CLI/CLI.hpp>)

# Where ksmc looks for ksmc-scene in an installation, relative to its own folder.
file(RELATIVE_PATH KSMC_LIBEXEC_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/ksmc)

add_executable(ksmc main.cpp scene_dispatch.cpp)
ksmc_target_defaults(ksmc)
set_source_files_properties(scene_dispatch.cpp PROPERTIES
                            COMPILE_DEFINITIONS KSMC_LIBEXEC_FROM_BIN="${KSMC_LIBEXEC_FROM_BIN}")
target_link_libraries(ksmc PRIVATE ksmc_cli)

add_executable(ksmc-scene scene_main.cpp)
ksmc_target_defaults(ksmc-scene)
target_link_libraries(ksmc-scene PRIVATE ksmc_cli_scene)
# Building ksmc builds ksmc-scene too, so `build/cli/ksmc scene ...` works after any build.
add_dependencies(ksmc ksmc-scene)

install(TARGETS ksmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ksmc-scene RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ksmc)
