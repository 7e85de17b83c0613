#!/usr/bin/env bash
# Makes the recognizer's training set: truth only (no video), seeds disjoint
# from the development set's (bench/make_devset.sh uses 1001-1032), over every
# skill, both frame rates, all three views, both sexes and statures drawn
# from the seed, plus motion capture that the development set does not use
# (01_01 outside the dev set's frames 100-700; 01_03 and the CMU
# cartwheel 88_07 as movements that are none of the skills, labelled unknown).
# Usage: bench/recognize_make_trainset.sh [OUT_DIR] [TAKEOFF_BINARY] [PER_SKILL]
#        (defaults: out/recognize/train, build/apps/takeoff/takeoff, 48)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/recognize/train}
bin=${2:-build/apps/takeoff/takeoff}
per_skill=${3:-48}
skills=(straight_jump tuck_jump pike_jump straddle_jump split_leap standing_long_jump
        back_tuck_salto flic_flac twisting_salto)
views=(side oblique front)
rates=(30 60)
sexes=(female male)
mkdir -p "$out"
s=0
for skill in "${skills[@]}"; do
  s=$((s + 1))
  for ((i = 0; i < per_skill; i++)); do
    seed=$((20000 + 100 * s + i))
    view=${views[$((i % 3))]}
    fps=${rates[$(((i / 3) % 2))]}
    sex=${sexes[$(((i / 6) % 2))]}
    "$bin" --quiet synth --truth-only --skill "$skill" --seed "$seed" --fps "$fps" \
      --view "$view" --sex "$sex" --out "$out/$(printf 'a_%s_%03d' "$skill" "$i")"
  done
done

# Motion capture: label (or "-" for none of the skills), file, first and last frame.
cmu=/usr/share/assimp/models/BVH
mocap=(
  "standing_long_jump $cmu/01_01.bvh 1 99"
  "standing_long_jump $cmu/01_01.bvh 700 1300"
  "standing_long_jump $cmu/01_01.bvh 1300 1900"
  "standing_long_jump $cmu/01_01.bvh 1900 2751"
  "- $cmu/01_03.bvh 1 1500"
  "- $cmu/01_03.bvh 1500 3000"
  "- $cmu/01_03.bvh 3000 4510"
  "- data/mocap/cmu/88_07.bvh 1 -1"
)
n=0
for entry in "${mocap[@]}"; do
  read -r skill file from to <<<"$entry"
  for view in side oblique; do
    n=$((n + 1))
    label=()
    [[ $skill != - ]] && label=(--skill "$skill")
    "$bin" --quiet synth --truth-only --bvh "$file" --from "$from" --to "$to" "${label[@]}" \
      --seed $((30000 + n)) --view "$view" \
      --out "$out/$(printf 'm_%02d_%s_%s' "$n" "$(basename "$file" .bvh)" "$view")" ||
      echo "skipped $file $from-$to" >&2
  done
done
