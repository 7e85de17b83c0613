#!/usr/bin/env bash
# The demo, until the tracker exists: renders a synthetic back tuck salto with
# exact ground truth, shows what `takeoff info` reads of the clip, extracts the
# image evidence the tracker will see, runs the biomechanics on the truth
# poses and scores them against the truth with `takeoff eval`.
# Leaves everything in demo-output/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${TAKEOFF_BIN:-build/apps/takeoff/takeoff}
out=demo-output
rm -rf "$out"
echo "== takeoff synth: a back tuck salto with exact truth"
"$bin" synth --skill back_tuck_salto --seed 1 --out "$out/clip"
echo "== takeoff info"
"$bin" info "$out/clip/clip.mp4"
echo "== takeoff evidence: silhouettes the tracker will see"
"$bin" evidence "$out/clip/clip.mp4" --out "$out/evidence"
echo "== takeoff biomech: jump metrics and what-if from the truth poses"
"$bin" biomech --poses "$out/clip/truth.json" --out "$out/analysis.json"
echo "== takeoff eval: those metrics against the truth"
"$bin" eval --truth "$out/clip/truth.json" --result "$out/analysis.json"
echo "demo: outputs in $out/ (clip/, evidence/, analysis.json)"
