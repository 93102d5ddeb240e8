#!/usr/bin/env bash
# The test command (README, and what .ci/run calls): installs what is missing, builds everything,
# checks formatting, runs every test through ctest, then a short bounded fuzz run of the parsers.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" --test
"$root/scripts/build.sh" -DKSMC_BUILD_TESTS=ON -DKSMC_BUILD_BENCH=ON
"$root/scripts/check_format.sh"
ctest --test-dir "${KSMC_BUILD_DIR:-$root/build}" -j "${KSMC_JOBS:-$(nproc)}" --output-on-failure
# libFuzzer on the .mln and .db parsers (clang, ASan+UBSan), 10 s each; KSMC_FUZZ_SECONDS=0 skips.
fuzz_seconds=${KSMC_FUZZ_SECONDS:-10}
if [ "$fuzz_seconds" -gt 0 ]; then
  # fmt_fuzz runs on request: scripts/fuzz.sh SECONDS fmt_fuzz
  "$root/scripts/fuzz.sh" "$fuzz_seconds" mln_parser_fuzz db_parser_fuzz model_check_fuzz \
    scene_json_fuzz lsp_server_fuzz object_db_fuzz
fi
