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
# The image flow (docs/scene-detect.md): the poses of the same scene's objects estimated from a
# rendered stereo pair (SIFT, the paper's Algorithm 1), then the analysis of what was detected, its
# overlay drawn over the left image, and the pose-estimation pictures in out/fig1-detect/.
rm -rf out/fig1-detect
build/cli/ksmc scene detect --calib examples/images/fig1/calib.json --db examples/images/fig1.db.yml.gz \
  -o out/fig1-detected.scene.json --debug out/fig1-detect
build/cli/ksmc scene analyze out/fig1-detected.scene.json -r rules/tabletop.mln \
  --graph out/fig1-detected.svg --overlay out/fig1-detected-overlay.png
