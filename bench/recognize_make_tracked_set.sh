#!/usr/bin/env bash
# Makes a set of rendered clips and the tracker's poses of them, for training
# the recognizer on what the tracker really measures (train) or for scoring
# it on clips never trained on (test). Each clip: OUT/<name>/{clip.mp4,
# camera.json, truth.json} from `takeoff synth`, then OUT/<name>/tracked/
# analysis.json from `takeoff analyze` (default cue). `takeoff train --clips
# OUT --poses tracked` pairs the tracked poses with the truth's labels.
# Seeds: train 50000+, test 60000+ (disjoint from the dev set's 1001-1032, the
# truth-only training set's 20100-20999 and 30000+, and the truth-only test
# set's 40000+). Image sizes, frame rates and views cycle as in the dev set.
# Clips already analysed are kept (the script resumes).
# Usage: bench/recognize_make_tracked_set.sh train|test [OUT_DIR] [TAKEOFF_BINARY] [PER_SKILL]
#        (defaults: out/recognize/tracked-<set>, build/apps/takeoff/takeoff, 10 / 5)
set -euo pipefail
cd "$(dirname "$0")/.."
set_name=${1:?usage: recognize_make_tracked_set.sh train|test [OUT] [BIN] [PER_SKILL]}
case $set_name in
  train) base=50000 default_per=10 ;;
  test) base=60000 default_per=5 ;;
  *) echo "recognize_make_tracked_set.sh: the set is train or test, got '$set_name'" >&2; exit 2 ;;
esac
out=${2:-out/recognize/tracked-$set_name}
bin=${3:-build/apps/takeoff/takeoff}
per_skill=${4:-$default_per}
skills=(straight_jump tuck_jump pike_jump straddle_jump split_leap standing_long_jump
        back_tuck_salto flic_flac twisting_salto)
sizes=(320x240 640x480 320x240)
rates=(30 60 30)
views=(side oblique front)
sexes=(female male)
mkdir -p "$out"
for ((i = 0; i < per_skill; i++)); do  # skill-major inside: a partial set covers every skill
  s=0
  for skill in "${skills[@]}"; do
    s=$((s + 1))
    name=$(printf '%s_%s_%03d' "${set_name:0:2}" "$skill" "$i")
    dir=$out/$name
    [[ -f $dir/tracked/analysis.json ]] && continue
    k=$((i % 3))
    "$bin" --quiet synth --skill "$skill" --seed $((base + 100 * s + i)) --size "${sizes[$k]}" \
      --fps "${rates[$k]}" --view "${views[$(((i / 3 + s) % 3))]}" \
      --sex "${sexes[$(((i + s) % 2))]}" --no-masks --out "$dir"
    mkdir -p "$dir/tracked"
    if ! "$bin" --quiet analyze "$dir/clip.mp4" --camera "$dir/camera.json" --out "$dir/tracked" \
        --no-report --no-history 2>"$dir/tracked/stderr.txt"; then
      echo "$name: analyze failed: $(head -c 300 "$dir/tracked/stderr.txt")" >&2
    fi
    echo "$name"
  done
done
