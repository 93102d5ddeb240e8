#!/usr/bin/env bash
# Growth of MC-SAT with the ground network (issue "inference users can trust", Performance):
# synthetic smokers of N people (gen_smoking.py N 10 0.3 1, the generator of smk2000), 1,000
# samples in one chain. Per size: ground clauses, the whole command's wall and CPU time and peak
# memory, the sampler's own seconds (JSON "seconds"), and the sampler's cost per sample and
# clause, with the growth factor to the previous size, and the peak per clause, whole and above the
# process's own (the peak RSS of `ksmc --version`: the executable and its libraries).
#   bench/growth.sh [KSMC] [N ...]     (default: build/cli/ksmc 2000 8000 32000 128000)
#   GROWTH_REPEATS=K bench/growth.sh ...  (K runs a size, the fastest sampler's figures)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=$(realpath "${1:-$root/build/cli/ksmc}")
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(2000 8000 32000 128000)
gen=$root/tests/data/corpus/synthetic-smokers/gen_smoking.py
mln=$root/tests/data/corpus/synthetic-smokers/smoking-bench.mln
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/time -f '%M' -o "$tmp/base" "$ksmc" --version >/dev/null
base=$(cat "$tmp/base")
printf '%8s %9s %9s %8s %8s %8s %9s %12s %7s %8s %8s\n' people clauses atoms wall_s cpu_s peak_MB \
  sampler_s ns/smp/cls growth B/clause net_B/cl
prev=""
for n in "${sizes[@]}"; do
  python3 "$gen" "$n" 10 0.3 1 "$tmp/smk$n.db"
  stats=$("$ksmc" ground "$mln" -e "$tmp/smk$n.db" -q Smokes,Cancer)
  clauses=$(sed -n 's/.*clauses: \([0-9]*\),.*/\1/p' <<<"$stats")
  atoms=$(sed -n 's/^atoms: \([0-9]*\) in the network.*/\1/p' <<<"$stats")
  # GROWTH_REPEATS runs per size (default 1): the figures of the run whose sampler was fastest
  # (a shared machine only adds time).
  sampler=""
  for ((r = 0; r < ${GROWTH_REPEATS:-1}; ++r)); do
    /usr/bin/time -f '%e %U %S %M' -o "$tmp/time" "$ksmc" infer "$mln" -e "$tmp/smk$n.db" \
      -q Smokes,Cancer --samples 1000 --chains 1 --format json -o "$tmp/out.json" 2>/dev/null
    s=$(python3 -c "import json; print(json.load(open('$tmp/out.json'))['seconds'])")
    if [ -z "$sampler" ] || awk -v a="$s" -v b="$sampler" 'BEGIN { exit !(a < b) }'; then
      sampler=$s
      read -r wall user sys rss <"$tmp/time"
    fi
  done
  per=$(awk -v s="$sampler" -v c="$clauses" 'BEGIN { printf "%.2f", s * 1e9 / 1000 / c }')
  growth=$([ -n "$prev" ] && awk -v a="$per" -v b="$prev" 'BEGIN { printf "%.2fx", a / b }' || echo "-")
  bpc=$(awk -v r="$rss" -v c="$clauses" 'BEGIN { printf "%.0f", r * 1024 / c }')
  net=$(awk -v r="$rss" -v b="$base" -v c="$clauses" 'BEGIN { printf "%.0f", (r - b) * 1024 / c }')
  printf '%8s %9s %9s %8s %8.2f %8.1f %9.3f %12s %7s %8s %8s\n' "$n" "$clauses" "$atoms" "$wall" \
    "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')" "$(awk -v r="$rss" 'BEGIN { print r / 1024 }')" \
    "$sampler" "$per" "$growth" "$bpc" "$net"
  prev=$per
done
