#!/usr/bin/env bash
# The tracker's figures on the development set (issue #6): `takeoff analyze`
# of every clip of DEVSET (with its camera.json), then `takeoff eval` of the
# results; the same with the clips' true silhouettes (--silhouettes masks/),
# which measures the tracker apart from the foreground extraction; and the
# accuracy / speed trade-off against the particle count on a subset.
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

echo "== computed silhouettes (the product) =="
SILHOUETTES=0 analyze_all "$out/computed"
"$bin" eval --truth-dir "$devset" --result-dir "$out/computed" --json "$out/computed.json"

echo
echo "== true silhouettes (the tracker alone) =="
SILHOUETTES=1 analyze_all "$out/oracle"
"$bin" eval --truth-dir "$devset" --result-dir "$out/oracle" --json "$out/oracle.json" | tail -n +1 | grep -E '^(clip|mean)'

echo
echo "== particle count trade-off (true silhouettes, clips 01 07 13 28) =="
subset=$out/subset
rm -rf "$subset"; mkdir -p "$subset"
for name in 01_straight_jump 07_back_tuck_salto 13_straddle_jump 28_mocap_88_01; do
  [[ -d $devset/$name ]] && ln -sfn "$(realpath "$devset/$name")" "$subset/$name"
done
for particles in 30 60 120 240; do
  echo "-- $particles particles"
  devset=$subset SILHOUETTES=1 analyze_all "$out/particles-$particles" --particles "$particles"
  "$bin" eval --truth-dir "$subset" --result-dir "$out/particles-$particles" | grep -E '^mean'
done
