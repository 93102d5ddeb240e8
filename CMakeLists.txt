cmake_minimum_required(VERSION 3.20)
project(ksmc VERSION 0.1.0 LANGUAGES CXX)

# Tests and benchmarks only when ksmc is the top-level project (as fmt does).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(KSMC_TOP_LEVEL ON)
else()
  set(KSMC_TOP_LEVEL OFF)
endif()
option(KSMC_BUILD_TESTS "Build the tests" ${KSMC_TOP_LEVEL})
option(KSMC_BUILD_BENCH "Build the benchmarks" ${KSMC_TOP_LEVEL})
option(KSMC_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(KSMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KSMC_UNITY_BUILD "Compile each of ksmc's libraries as one translation unit" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(KSMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(KsmcOpenCV)  # core, imgproc; calib3d for a test (docs/startup.md)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # PNG/JPEG reading, PNG writing

# Warnings for our own targets only.
function(ksmc_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# One translation unit for a whole library (CMake's unity build), where the files share heavy
# header-only code (CLI11, nlohmann/json, Eigen): its inline functions and templates are then
# compiled once per library instead of once per file, which halves a fresh build's CPU time
# (docs/startup.md "Build time"). A change to one file recompiles the library's one unit;
# developers who prefer per-file rebuilds configure with -DKSMC_UNITY_BUILD=OFF.
function(ksmc_unity_build target)
  if(KSMC_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
endfunction()

add_subdirectory(grammar)
add_subdirectory(engine)
add_subdirectory(scene)
add_subdirectory(format)
add_subdirectory(lsp)
add_subdirectory(cli)

if(KSMC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(KSMC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(KSMC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation and the Debian package (docs/install.md).
include(KsmcInstall)
