#!/usr/bin/env bash
# The default `ksmc infer` on hard models (issue "inference users can trust"): does the command
# end by itself within its bound, do two seeds agree, and when they do not, does the output say
# so? Cases: a UW-CSE-like department of 68 people (bench/engine/gen_cse.py, Tuffy's `cse` built
# alike: 4,760 query atoms, 325,368 clauses) and, when the corpus is at hand, Tuffy's `class`.
#   bench/hard_defaults.sh [KSMC] [CORPUS_DIR]   (default build/cli/ksmc, ../shared/corpus)
# Per case and seed: wall seconds, samples, "converged", sampled atoms that miss the criteria;
# then the largest difference between the two seeds' marginals and whether the two outputs
# name atoms that are not converged.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=$(realpath "${1:-$root/build/cli/ksmc}")
corpus=${2:-"$root/../shared/corpus"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$root/bench/engine/gen_cse.py" 68 1 "$tmp/cse.mln" "$tmp/cse.db"

run_case() {
  local name=$1 mln=$2 db=$3 query=$4
  for seed in 1 2; do
    /usr/bin/time -f '%e' -o "$tmp/time" "$ksmc" infer "$mln" -e "$db" -q "$query" --seed "$seed" \
      --format json -o "$tmp/$name.$seed.json" 2>"$tmp/$name.$seed.err"
    python3 - "$tmp/$name.$seed.json" "$(cat "$tmp/time")" "$name" "$seed" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
missed = sum(1 for v in d.get("diagnostics", {}).values() if not v["ok"])
print(f"{sys.argv[3]:6} seed {sys.argv[4]}: {float(sys.argv[2]):6.1f} s, {d['samples']} samples, "
      f"converged {str(d['converged']).lower()}, {missed} atoms miss the criteria")
EOF
  done
  python3 - "$tmp/$name.1.json" "$tmp/$name.2.json" "$tmp/$name.1.err" "$tmp/$name.2.err" "$name" <<'EOF'
import json, sys
a, b = (json.load(open(p))["marginals"] for p in sys.argv[1:3])
gap = max(abs(a[k] - b[k]) for k in a)
named = all("NOT converged" in open(p).read() and "worst:" in open(p).read() for p in sys.argv[3:5])
print(f"{sys.argv[5]:6} largest seed-to-seed gap {gap:.3f}; both outputs name unconverged atoms: "
      f"{'yes' if named else 'no'}")
EOF
}

run_case cse "$tmp/cse.mln" "$tmp/cse.db" advisedBy,professor,student
if [ -f "$corpus/tuffy/class/evidence.db" ]; then
  run_case class "$corpus/tuffy/class/prog.mln" "$corpus/tuffy/class/evidence.db" category
else
  echo "class: skipped ($corpus/tuffy/class/evidence.db not found)"
fi
