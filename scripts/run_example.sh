#!/usr/bin/env bash
# The main job (README command 1): installs what is missing to build and run ksmc (no test
# tools), builds only the two executables (no tests, no benchmarks), then checks the paper's
# rules and analyzes the example scene shaped like the paper's Fig. 1 with them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
# -O2 without debug information: the debug information is about 30 % of the compile time of the
# Eigen/FCL-heavy scene files (pnp.cpp: 23.8 s -> 16.6 s CPU; -O3 would take 19.0 s), and the main
# job does not need it (scripts/test.sh builds with it on a fresh checkout).
KSMC_TARGETS="ksmc ksmc-scene" "$root/scripts/build.sh" -DKSMC_BUILD_TESTS=OFF -DKSMC_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG"
cd "$root"
mkdir -p out
build/cli/ksmc check rules/tabletop.mln
build/cli/ksmc scene analyze examples/scenes/fig1.scene.json -r rules/tabletop.mln \
  --graph out/fig1.svg --overlay out/fig1-overlay.png --report out/fig1-report.json
