#!/usr/bin/env bash
# Makes the standard development set: 27 authored clips, every skill three
# times, over both image sizes, both frame rates and all three views, each
# with its own athlete, room, light and camera (drawn from the seed), and 5
# clips driven by real motion capture (CMU, data/mocap/cmu and 01_01), whose
# truth follows the real motion.
# Usage: bench/make_devset.sh [OUT_DIR] [TAKEOFF_BINARY]
#        (defaults: out/devset, build/apps/takeoff/takeoff)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/devset}
bin=${2:-build/apps/takeoff/takeoff}
skills=(straight_jump tuck_jump pike_jump straddle_jump split_leap standing_long_jump
        back_tuck_salto flic_flac twisting_salto)
sizes=(320x240 640x480 320x240)
rates=(30 60 30)
views=(side oblique side)
mkdir -p "$out"
n=0
for i in 0 1 2; do
  for skill in "${skills[@]}"; do
    n=$((n + 1))
    view=${views[$i]}
    # front views for the jumps that go straight up
    if [[ $i == 2 && ($skill == straight_jump || $skill == tuck_jump || $skill == straddle_jump) ]]; then
      view=front
    fi
    name=$(printf '%02d_%s' "$n" "$skill")
    "$bin" --quiet synth --skill "$skill" --seed $((1000 + n)) --size "${sizes[$i]}" \
      --fps "${rates[$i]}" --view "$view" --out "$out/$name"
    echo "$name ${sizes[$i]} ${rates[$i]} fps $view"
  done
done

# Real motion: label, file, frame range.
bvh=(
  "back_tuck_salto data/mocap/cmu/88_01.bvh 1 -1"
  "flic_flac data/mocap/cmu/90_09.bvh 1 -1"
  "standing_long_jump data/mocap/cmu/16_06.bvh 1 -1"
  "back_tuck_salto data/mocap/cmu/88_05.bvh 1 -1"
  "standing_long_jump /usr/share/assimp/models/BVH/01_01.bvh 100 700"
)
for entry in "${bvh[@]}"; do
  read -r skill file from to <<<"$entry"
  n=$((n + 1))
  name=$(printf '%02d_mocap_%s' "$n" "$(basename "$file" .bvh)")
  "$bin" --quiet synth --bvh "$file" --from "$from" --to "$to" --skill "$skill" \
    --seed $((1000 + n)) --out "$out/$name"
  echo "$name 320x240 30 fps side (motion capture)"
done
