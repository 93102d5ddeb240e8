#!/usr/bin/env bash
# The test command (README, and what .ci/run calls): installs what is missing, builds everything,
# checks formatting, and runs every test through ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
"$root/scripts/check_format.sh"
ctest --test-dir "${KSMC_BUILD_DIR:-$root/build}" -j "${KSMC_JOBS:-$(nproc)}" --output-on-failure
