#!/usr/bin/env bash
# The main job (README command 1): installs what is missing, builds, and analyzes the example
# scene shaped like the paper's Fig. 1 with the paper's rules.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
cd "$root"
mkdir -p out
build/cli/ksmc check rules/tabletop.mln
build/cli/ksmc scene analyze examples/scenes/fig1.scene.json -r rules/tabletop.mln \
  --graph out/fig1.svg --overlay out/fig1-overlay.png --report out/fig1-report.json
