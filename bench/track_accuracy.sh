#!/usr/bin/env bash
# The tracker's figures on the development set (issues #6 and #10):
# `takeoff analyze` of every clip of DEVSET (with its camera.json), then
# `takeoff eval` of the results, side by side in one run:
#   product     the default (--cue auto: MoveNet lightning inside the filter);
#   cue off     the generative tracker alone (--cue none);
#   detector    MoveNet alone, no tracker (build/bench/cue_accuracy);
# then the accuracy / speed trade-off against the particle count on a subset,
# and, with TRUE_SILHOUETTES=1, the tracker on the clips' true silhouettes
# (--silhouettes masks/), apart from the foreground extraction.
# Usage: bench/track_accuracy.sh [DEVSET] [TAKEOFF_BINARY] [OUT]
#        (defaults: out/devset, build/apps/takeoff/takeoff, out/track-bench)
set -euo pipefail
cd "$(dirname "$0")/.."
devset=${1:-out/devset}
bin=${2:-build/apps/takeoff/takeoff}
out=${3:-out/track-bench}
[[ -d $devset ]] || { echo "no development set at $devset (make it with bench/make_devset.sh)" >&2; exit 3; }

# analyze_all RESULT_DIR [extra analyze flags...]: prints frames and tracking seconds.
analyze_all() {
  local result=$1; shift
  local frames=0 start end
  start=$(date +%s.%N)
  for clip in "$devset"/*/; do
    clip=${clip%/}
    local name
    name=$(basename "$clip")
    [[ -f $clip/truth.json ]] || continue
    local extra=()
    if [[ ${SILHOUETTES:-0} == 1 ]]; then extra=(--silhouettes "$clip/masks"); fi
    mkdir -p "$result/$name"
    if ! "$bin" --quiet analyze "$clip/clip.mp4" --camera "$clip/camera.json" --out "$result/$name" --no-report \
        "${extra[@]}" "$@" 2>"$result/$name/stderr.txt"; then
      echo "  $name: $(cat "$result/$name/stderr.txt")"
    fi
    frames=$((frames + $(grep -c '"frame":' "$clip/truth.json" || true)))
  done
  end=$(date +%s.%N)
  echo "  $frames frames in $(echo "$end - $start" | bc) s wall (whole analyze, both passes, incl. start-up)"
}

echo "== product: computed silhouettes, learned cue (--cue auto) =="
SILHOUETTES=0 analyze_all "$out/product"
"$bin" eval --truth-dir "$devset" --result-dir "$out/product" --json "$out/product.json"

echo
echo "== cue off: computed silhouettes, the generative tracker alone (--cue none) =="
SILHOUETTES=0 analyze_all "$out/cue-off" --cue none
"$bin" eval --truth-dir "$devset" --result-dir "$out/cue-off" --json "$out/cue-off.json" | grep -E '^(clip|mean)'

echo
echo "== detector alone (MoveNet lightning, its own following crop; 12 COCO keypoints) =="
cue_bench=${CUE_BENCH:-$(dirname "$bin")/../../bench/cue_accuracy}
if [[ -x $cue_bench ]]; then "$cue_bench" "$devset" --model lightning | grep -E '^(all|salto)'; else echo "  ($cue_bench not built)"; fi

if [[ ${TRUE_SILHOUETTES:-0} == 1 ]]; then
  echo
  echo "== true silhouettes (the tracker alone, cue on) =="
  SILHOUETTES=1 analyze_all "$out/oracle"
  "$bin" eval --truth-dir "$devset" --result-dir "$out/oracle" --json "$out/oracle.json" | grep -E '^(clip|mean)'
fi

echo
echo "== particle count trade-off (computed silhouettes, cue on; clips 01 07 13 28) =="
subset=$out/subset
rm -rf "$subset"; mkdir -p "$subset"
for name in 01_straight_jump 07_back_tuck_salto 13_straddle_jump 28_mocap_88_01; do
  [[ -d $devset/$name ]] && ln -sfn "$(realpath "$devset/$name")" "$subset/$name"
done
for particles in 30 60 120 240; do
  echo "-- $particles particles"
  devset=$subset SILHOUETTES=0 analyze_all "$out/particles-$particles" --particles "$particles"
  "$bin" eval --truth-dir "$subset" --result-dir "$out/particles-$particles" | grep -E '^mean'
done
