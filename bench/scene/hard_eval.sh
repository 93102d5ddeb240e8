#!/usr/bin/env bash
# Scenes right on the hard sets of scripts/make_hard_sets.sh, one line per kind:
#   bench/scene/hard_eval.sh SETS PART RULES [scene eval flags...]
# e.g. bench/scene/hard_eval.sh out/hard dev rules/tabletop.mln --pose-prior unobserved
# PART is dev or tune (tuned on), held_out (a check) or final (the clean hold-out, run once at the
# end); see scripts/make_hard_sets.sh. KSMC overrides the binary.
# Each kind's full `scene eval` output goes to SETS/PART/KIND.eval.txt.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
ksmc=${KSMC:-$root/build/cli/ksmc-scene}
sets=$1 part=$2 rules=$3
shift 3
for kind in fig1 towers boards objects15 objects30; do
  dir="$sets/$part/$kind"
  [ -d "$dir" ] || continue
  start=$(date +%s.%N)
  "$ksmc" scene eval "$dir" -r "$rules" "$@" > "$dir.eval.txt"
  end=$(date +%s.%N)
  printf '%-10s %s  (%.1f s)\n' "$kind" "$(grep '^correct:' "$dir.eval.txt")" "$(echo "$end - $start" | bc)"
done
