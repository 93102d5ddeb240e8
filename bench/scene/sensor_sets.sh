#!/usr/bin/env bash
# Issue #13 measurement (docs/scene-eval.md, "Sensors, outliers and hypotheses"): the harder sets
# of scripts/make_hard_sets.sh (issue #14: the paper's 640 x 480, f = 525 px camera, 14 keypoints an
# object, 2 deg / 4 mm, +1 px) observed with each sensor, then `scene eval` on each.
#   [RULES=rules/FILE.mln] bench/scene/sensor_sets.sh OUT [COUNT] [SEED] [scene eval flags...]
# Sensors: stereo (baseline 0.12 m), rgbd (c0 0.5 mm, c2 1.4e-3 / m), mono, mono with 10 % outliers
# (evaluated with --likelihood robust and gaussian). Kinds: fig1, towers, objects15 (COUNT scenes,
# default 20; objects15 at most 10). Runs under nice; each eval is bounded by timeout 1200 s.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
ksmc=${KSMC:-$root/build/cli/ksmc}
rules=${RULES:-$root/rules/tabletop.mln}
out=${1:?OUT}
count=${2:-20}
seed=${3:-1001}
shift $(( $# < 3 ? $# : 3 ))
big=$(( count < 10 ? count : 10 ))
cam="--image-width 640 --image-height 480 --focal-px 525 --keypoints-per-object 14
     --pose-noise 2,4 --keypoint-noise 1"
declare -A kinds=(
  [fig1]="--count $count"
  [towers]="--count $count --min-boxes 1 --max-boxes 3 --tower-probability 1 --hidden-under-stack
            --hidden-probability 0.8 --lean-probability 0 --false-probability 0.2"
  [objects15]="--count $big --min-boxes 8 --max-boxes 12 --stack-probability 0.5
               --touch-probability 0.3 --tower-probability 0.1 --hidden-under-stack
               --min-objects 15 --max-objects 15"
)
declare -A sensors=(
  [stereo]="--sensor stereo" [rgbd]="--sensor rgbd" [mono]="--sensor mono"
  [mono_outliers]="--sensor mono --outliers 0.1"
)
mkdir -p "$out"
for kind in fig1 towers objects15; do
  for sensor in stereo rgbd mono mono_outliers; do
    dir=$out/$sensor/$kind
    mkdir -p "$out/$sensor"
    [ -d "$dir" ] || nice "$ksmc" scene synth --seed "$seed" ${kinds[$kind]} $cam ${sensors[$sensor]} \
      -o "$dir" > /dev/null || exit 1
    likelihoods=gaussian
    [ "$sensor" = mono_outliers ] && likelihoods="robust gaussian"
    for lik in $likelihoods; do
      start=$(date +%s.%N)
      result=$(timeout 1200 nice "$ksmc" scene eval "$dir" -r "$rules" --likelihood "$lik" \
               "$@" -o "$dir.$lik.txt" && grep -E "^correct" "$dir.$lik.txt")
      end=$(date +%s.%N)
      echo "$sensor $kind $lik: $result (wall $(echo "$end - $start" | bc) s)"
    done
  done
done
