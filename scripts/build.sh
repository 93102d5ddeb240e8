#!/usr/bin/env bash
# Configures and builds ksmc in build/ (Release with debug info). Extra arguments go to cmake.
#   KSMC_TARGETS="ksmc ksmc-scene" scripts/build.sh   builds only those targets (default: all)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${KSMC_BUILD_DIR:-$root/build}
jobs=${KSMC_JOBS:-$(nproc)}
mkdir -p "$build"
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Lets ccache cache the files compiled with the precompiled CLI11 header (cli/CMakeLists.txt).
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
fi
cmake -S "$root" -B "$build" -G Ninja "${launcher[@]}" "$@" > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
targets=()
for t in ${KSMC_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j "$jobs" "${targets[@]}"
