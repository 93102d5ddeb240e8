#!/usr/bin/env bash
# bench/scene/verify_ab.sh DIR [N]: A/B wall time of scene detect on a kept bench folder: the old behaviour (--verify off
# --seed-inliers 4) against the defaults, alternating per scene, one core.
dir=$1; ksmc=${KSMC:-build/cli/ksmc}; n=${2:-15}
for i in $(seq -f "%04g" 0 $((n - 1))); do
  for opt in "--verify off --seed-inliers 4" ""; do
    s=$(date +%s.%N)
    taskset -c 0 $ksmc scene detect --calib $dir/scene_$i.render/calib.json --db $dir/scene_$i.db.ksdb -o /tmp/ab.json $opt > /dev/null
    e=$(date +%s.%N)
    echo "${opt:-default} $(echo "$e - $s" | bc)"
  done
done | python3 -c "
import sys, statistics as st
t = {}
for l in sys.stdin:
    k, v = l.rsplit(' ', 1); t.setdefault(k, []).append(float(v))
for k, v in t.items(): print(f'{k}: median {st.median(v):.3f} s, max {max(v):.3f} s')
a, b = list(t.values())
print('ratio of medians default/old', round(st.median(b) / st.median(a), 3))
"
