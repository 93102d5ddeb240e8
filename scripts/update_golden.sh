#!/usr/bin/env bash
# Rewrites the expectations of CLI golden cases from the current build: scripts/update_golden.sh [CASE...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=${KSMC:-$root/build/cli/ksmc}
cd "$root/tests/cli"
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=($(ls -d */ | tr -d /))
for c in "${cases[@]}"; do python3 run_case.py "$c" "$ksmc" --update; done
