#!/usr/bin/env bash
# The main job (README command 1): installs what is missing to build and run ksmc (no test
# tools), builds only the two executables (no tests, no benchmarks), then checks the paper's
# rules and analyzes the example scene shaped like the paper's Fig. 1 with them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
KSMC_TARGETS="ksmc ksmc-scene" "$root/scripts/build.sh" -DKSMC_BUILD_TESTS=OFF -DKSMC_BUILD_BENCH=OFF
cd "$root"
mkdir -p out
build/cli/ksmc check rules/tabletop.mln
build/cli/ksmc scene analyze examples/scenes/fig1.scene.json -r rules/tabletop.mln \
  --graph out/fig1.svg --overlay out/fig1-overlay.png --report out/fig1-report.json
