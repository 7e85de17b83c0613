#!/usr/bin/env bash
# Makes a held-apart test set for the recognizer, larger than the dev set:
# truth only, authored motion, seeds 40000+ (disjoint from the dev set's
# 1001-1032 and the training set's 20100-20999 and 30000+), every skill over
# both frame rates, all three views and both sexes.
# Usage: bench/recognize_make_testset.sh [OUT_DIR] [TAKEOFF_BINARY] [PER_SKILL]
#        (defaults: out/recognize/test, build/apps/takeoff/takeoff, 20)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/recognize/test}
bin=${2:-build/apps/takeoff/takeoff}
per_skill=${3:-20}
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
    "$bin" --quiet synth --truth-only --skill "$skill" --seed $((40000 + 100 * s + i)) \
      --fps "${rates[$((i % 2))]}" --view "${views[$((i % 3))]}" --sex "${sexes[$(((i / 2) % 2))]}" \
      --out "$out/$(printf 't_%s_%03d' "$skill" "$i")"
  done
done
