#!/usr/bin/env bash
# The demo: renders a synthetic straight jump with exact ground truth (a clip
# the tracker has never seen: its seed is not in the development set), shows
# what `takeoff info` reads of it, runs the whole product on the video
# (`takeoff analyze`: tracking, biomechanics, skill, overlay, report, CSV,
# exports) and scores the result against the truth with `takeoff eval`; then
# the biomechanics of the truth poses alone, for comparison.
# Leaves everything in demo-output/ (the history goes to demo-output/history.db).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${TAKEOFF_BIN:-build/apps/takeoff/takeoff}
out=demo-output
rm -rf "$out"
echo "== takeoff synth: a straight jump with exact truth"
"$bin" synth --skill straight_jump --seed 1 --out "$out/clip"
echo "== takeoff info"
"$bin" info "$out/clip/clip.mp4"
echo "== takeoff analyze: the video in, the coach's outputs out"
"$bin" analyze "$out/clip/clip.mp4" --camera "$out/clip/camera.json" --out "$out/analysis" \
  --athlete-name demo --db "$out/history.db"
echo "== takeoff eval: the tracked analysis against the truth"
"$bin" eval --truth "$out/clip/truth.json" --result "$out/analysis/analysis.json"
echo "== takeoff biomech + eval: the biomechanics of the truth poses alone"
"$bin" biomech --poses "$out/clip/truth.json" --out "$out/truth-analysis.json"
"$bin" eval --truth "$out/clip/truth.json" --result "$out/truth-analysis.json" | head -3
echo "== takeoff history"
"$bin" history --db "$out/history.db"
echo "demo: outputs in $out/ (analysis/report.html, analysis/overlay.mp4, analysis/analysis.json, ...)"
