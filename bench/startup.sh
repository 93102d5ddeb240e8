#!/usr/bin/env bash
# Whole-process start-up timings (docs/startup.md): the median wall time of N runs (default 10)
# of each case, and the number of shared libraries the executables load.
#   bench/startup.sh [KSMC] [SMOKERS_DIR]
#     KSMC         the ksmc executable (default build/cli/ksmc)
#     SMOKERS_DIR  a folder with smoking-bench.mln and smk2000.db; default: smk2000.db made by
#                  tests/data/corpus/synthetic-smokers/gen_smoking.py 2000 10 0.3 1 (byte-identical
#                  to the corpus file Alchemy's 3.9 s was measured on).
#   KSMC_RUNS=N bench/startup.sh ...   (runs a case; default 10)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=$(realpath "${1:-$root/build/cli/ksmc}")
runs=${KSMC_RUNS:-10}
cd "$root"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ -n "${2:-}" ]; then
  smokers=$2
else
  smokers=$tmp/smokers
  mkdir -p "$smokers"
  cp tests/data/corpus/synthetic-smokers/smoking-bench.mln "$smokers/"
  python3 tests/data/corpus/synthetic-smokers/gen_smoking.py 2000 10 0.3 1 "$smokers/smk2000.db"
fi
printf 'Smokes(person)\nCancer(person)\n1.5 Smokes(x) => Cancer(x)\n' >"$tmp/three.mln"

# median NAME CMD...: runs CMD $runs times (output discarded); prints the median wall time and
# the median CPU time (user + system) in ms. CPU time is what a loaded machine distorts least.
median() {
  local name=$1
  shift
  local walls=() cpus=() TIMEFORMAT='%3R %3U %3S' r u s
  for ((i = 0; i < runs; ++i)); do
    { time "$@" >/dev/null 2>&1; } 2>"$tmp/time" || { echo "$name: command failed: $*" >&2; return 1; }
    read -r r u s <"$tmp/time"
    walls+=("$r")
    cpus+=("$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')")
  done
  local stat='{ a[NR] = $1 } END { n = NR; m = (n % 2) ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2; printf "%.1f", m * 1000 }'
  printf '%-44s wall %8s ms  cpu %8s ms  (median of %d runs; wall min %s ms)\n' "$name" \
    "$(printf '%s\n' "${walls[@]}" | sort -g | awk "$stat")" \
    "$(printf '%s\n' "${cpus[@]}" | sort -g | awk "$stat")" "$runs" \
    "$(printf '%s\n' "${walls[@]}" | sort -g | head -1 | awk '{ printf "%.1f", $1 * 1000 }')"
}

libs() {  # libs EXE: number of shared libraries the dynamic loader maps for it
  LD_TRACE_LOADED_OBJECTS=1 "$1" 2>/dev/null | grep -c '=>' || true
}
scene=$(dirname "$ksmc")/ksmc-scene
echo "ksmc: $(libs "$ksmc") shared libraries$([ -x "$scene" ] && echo "; ksmc-scene: $(libs "$scene")")"
median "baseline: /bin/true (process start)" /bin/true
median "ksmc --version" "$ksmc" --version
median "ksmc check (3-line model)" "$ksmc" check "$tmp/three.mln" -w
median "ksmc infer exact (ProbCog smokers)" "$ksmc" infer \
  tests/data/corpus/probcog/test_smokers/wts.smoking.mln \
  -e tests/data/corpus/probcog/test_smokers/smoking-test-peopleonly.db -q Smokes,Cancer --method exact
median "ksmc scene analyze (fig1)" "$ksmc" scene analyze examples/scenes/fig1.scene.json \
  -r rules/tabletop.mln
if [ -f "$smokers/smk2000.db" ]; then
  median "ksmc infer smk2000, 1,000 MC-SAT samples (1 chain)" "$ksmc" infer \
    "$smokers/smoking-bench.mln" -e "$smokers/smk2000.db" -q Smokes,Cancer --samples 1000 --seed 1 \
    --chains 1
  median "ksmc infer smk2000, 2 chains x 500 samples" "$ksmc" infer "$smokers/smoking-bench.mln" \
    -e "$smokers/smk2000.db" -q Smokes,Cancer --samples 500 --chains 2 --seed 1
  median "ksmc infer smk2000, --samples 1000 (4 chains)" "$ksmc" infer \
    "$smokers/smoking-bench.mln" -e "$smokers/smk2000.db" -q Smokes,Cancer --samples 1000 --seed 1
else
  echo "smk2000: skipped ($smokers/smk2000.db not found; pass the folder as the second argument)"
fi
