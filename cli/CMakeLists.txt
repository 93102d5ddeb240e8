# Two executables (docs/startup.md): ksmc holds the MLN commands and links only grammar + engine;
# `ksmc scene ...` runs ksmc-scene (cli/scene_dispatch.cpp), which links the scene libraries
# (OpenCV, FCL, Graphviz). One file per subcommand; shared plumbing in common/load/run_app.

# The version and commit (`git describe --always --dirty`), refreshed at every build
# (cmake/KsmcVersion.cmake writes the header only when it changes).
find_package(Git QUIET)
set(KSMC_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.hpp)
add_custom_target(ksmc_version
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in
          -DOUT=${KSMC_VERSION_HEADER} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DPROJECT_VERSION=${PROJECT_VERSION} -DGIT=${GIT_EXECUTABLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/KsmcVersion.cmake
  BYPRODUCTS ${KSMC_VERSION_HEADER}
  COMMENT "Version header (git describe)"
  VERBATIM)

# The MLN commands (and the plumbing the scene commands share).
add_library(ksmc_cli STATIC
  common.cpp
  load.cpp
  dialect_option.cpp
  ground_setup.cpp
  grounding_flags.cpp
  alchemy_flags.cpp
  run_app.cpp
  scene_dispatch.cpp
  check_command.cpp
  ground_command.cpp
  infer_command.cpp
  infer_output.cpp
  learn_command.cpp
  fmt_command.cpp
  lsp_command.cpp
)
ksmc_target_defaults(ksmc_cli)
ksmc_unity_build(ksmc_cli)
add_dependencies(ksmc_cli ksmc_version)
# cli/version.hpp (run_app.cpp).
target_include_directories(ksmc_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Eigen and nlohmann/json are header-only (no run-time library): the same compile flags as the
# scene commands' files, so that one compiled object serves both (ccache).
target_link_libraries(ksmc_cli PUBLIC ksmc::engine CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json Eigen3::Eigen)
target_link_libraries(ksmc_cli PUBLIC ksmc::format ksmc::lsp)
# CLI11 (header-only, 114,000 lines preprocessed) was half the compile time of every command's
# file. In a unity build (KSMC_UNITY_BUILD) each library is one unit that parses it once; without
# one it is compiled once per library as a precompiled header (docs/startup.md "Build time").
if(NOT KSMC_UNITY_BUILD)
  target_precompile_headers(ksmc_cli PRIVATE <CLI/CLI.hpp>)
endif()

# The scene commands.
add_library(ksmc_cli_scene STATIC
  scene_command.cpp
  evidence_flags.cpp
  scene_analyze_command.cpp
  scene_synth_command.cpp
  scene_eval_command.cpp
  scene_import_bop_command.cpp
  scene_draw.cpp
  scene_imaging_dispatch.cpp
)
ksmc_target_defaults(ksmc_cli_scene)
ksmc_unity_build(ksmc_cli_scene)
# Not ksmc::scene: the pictures come from the module (cli/scene_draw.cpp).
target_link_libraries(ksmc_cli_scene PUBLIC ksmc_cli ksmc::scene_model ksmc::scene_evidence
                      ksmc::scene_analysis ksmc::scene_datasets ksmc::scene_report
                      nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
if(NOT KSMC_UNITY_BUILD)
  target_precompile_headers(ksmc_cli_scene PRIVATE <CLI/CLI.hpp>)
endif()

# `scene model`, `scene render`, `scene detect` (scene/imaging, OpenCV SIFT): their own
# executable ksmc-scene-imaging, which ksmc-scene runs (cli/scene_imaging_dispatch.cpp).
add_library(ksmc_cli_scene_imaging STATIC
  scene_imaging_common.cpp
  scene_model_command.cpp
  scene_render_command.cpp
  scene_detect_command.cpp
)
ksmc_target_defaults(ksmc_cli_scene_imaging)
ksmc_unity_build(ksmc_cli_scene_imaging)
target_link_libraries(ksmc_cli_scene_imaging PUBLIC ksmc_cli ksmc::scene_imaging
                      nlohmann_json::nlohmann_json)
if(NOT KSMC_UNITY_BUILD)
  target_precompile_headers(ksmc_cli_scene_imaging PRIVATE <CLI/CLI.hpp>)
endif()

# Where ksmc looks for ksmc-scene in an installation, relative to its own folder.
file(RELATIVE_PATH KSMC_LIBEXEC_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/ksmc)
target_compile_definitions(ksmc_cli PRIVATE KSMC_LIBEXEC_FROM_BIN="${KSMC_LIBEXEC_FROM_BIN}")

# main.cpp and scene_main.cpp include no CLI11 (cli/run_app.hpp run_main).
add_executable(ksmc main.cpp)
ksmc_target_defaults(ksmc)
target_link_libraries(ksmc PRIVATE ksmc_cli)

add_executable(ksmc-scene scene_main.cpp)
ksmc_target_defaults(ksmc-scene)
target_link_libraries(ksmc-scene PRIVATE ksmc_cli_scene)
# Building ksmc builds ksmc-scene too, so `build/cli/ksmc scene ...` works after any build.
add_dependencies(ksmc ksmc-scene)
# ksmc-scene loads its pictures from ksmc-scene-draw.so (scene/render), built beside it.
add_dependencies(ksmc-scene ksmc-scene-draw)

install(TARGETS ksmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ksmc-scene RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ksmc)

add_executable(ksmc-scene-imaging scene_imaging_main.cpp)
ksmc_target_defaults(ksmc-scene-imaging)
target_link_libraries(ksmc-scene-imaging PRIVATE ksmc_cli_scene_imaging)
add_dependencies(ksmc-scene ksmc-scene-imaging)
install(TARGETS ksmc-scene-imaging RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ksmc)
