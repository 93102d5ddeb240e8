#!/usr/bin/env bash
# The harder test sets of issue #14 (docs/scene-eval.md, "Harder sets"), written with
# `ksmc scene synth` under OUT (default out/hard): the paper's camera (640 x 480, f = 525 px),
# 14 keypoints an object, 2 deg / 4 mm pose noise, 1 px keypoint noise.
#   scripts/make_hard_sets.sh [OUT] [COUNT]
# Each kind is written three times: dev/<kind> (seed 1, the set tuned on), held_out/<kind> (seed
# 1001, kept for the final measurement only) and final/<kind> (seed 3001, first run in session 6
# after held_out had been looked at: a clean held-out figure). tune/<kind> (seed 4001, added in
# session 7) is a second set to tune on. COUNT scenes a set (default 20; 10 for the 15- and
# 30-object sets). fresh/<kind> (seed 9001, added in session 9, first run after every choice of
# that session) has COUNT scenes of every kind, the 15- and 30-object ones too. Existing sets are
# left as they are.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=${KSMC:-$root/build/cli/ksmc}
out=${1:-$root/out/hard}
count=${2:-20}
big=$(( count < 10 ? count : 10 ))
cam="--image-width 640 --image-height 480 --focal-px 525 --keypoints-per-object 14
     --pose-noise 2,4 --keypoint-noise 1"
declare -A kinds=(
  # Fig. 1-like scenes and stacks: the default composition (2-5 columns of 1-3 boxes, a leaning
  # board, a hidden supporter, a false estimate, each with the default probability).
  [fig1]="--count $count"
  # Towers of 4-6 boxes, any box but the top one removed (the box over the gap is hidden).
  [towers]="--count $count --min-boxes 1 --max-boxes 3 --tower-probability 1 --hidden-under-stack
            --hidden-probability 0.8 --lean-probability 0 --false-probability 0.2"
  # Boards: A-frames, boards against a side face, boards on a top edge.
  [boards]="--count $count --min-boxes 2 --max-boxes 4 --aframe-probability 0.6
            --prop-probability 0.6 --lean-probability 0.6 --hidden-probability 0.2
            --false-probability 0.2"
  # 15 objects: 8-12 columns, bases touching across columns, a tower now and then.
  [objects15]="--count $big --min-boxes 8 --max-boxes 12 --stack-probability 0.5
               --touch-probability 0.3 --tower-probability 0.1 --hidden-under-stack
               --min-objects 15 --max-objects 15"
  # 28-30 objects: 12-16 columns, mostly stacks.
  [objects30]="--count $big --min-boxes 12 --max-boxes 16 --stack-probability 0.8
               --stack3-probability 0.6 --touch-probability 0.3 --tower-probability 0.15
               --hidden-under-stack --lean-probability 0.5 --aframe-probability 0.3
               --min-objects 28 --max-objects 30"
)
mkdir -p "$out/dev" "$out/held_out" "$out/final" "$out/tune" "$out/fresh"
for kind in fig1 towers boards objects15 objects30; do
  for part in dev held_out final tune fresh; do
    seed=1
    [ "$part" = held_out ] && seed=1001
    [ "$part" = final ] && seed=3001
    [ "$part" = tune ] && seed=4001
    [ "$part" = fresh ] && seed=9001
    dir="$out/$part/$kind"
    if [ -d "$dir" ] && [ -n "$(ls -A "$dir")" ]; then
      echo "$dir: exists, kept"
      continue
    fi
    # shellcheck disable=SC2086
    flags=${kinds[$kind]}
    [ "$part" = fresh ] && flags=${flags//--count $big/--count $count}
    "$ksmc" scene synth --seed "$seed" -o "$dir" $cam $flags
  done
done
