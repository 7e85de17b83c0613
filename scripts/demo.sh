#!/usr/bin/env bash
# The demo: renders a synthetic back tuck salto with exact ground truth,
# shows what `takeoff info` reads of it, and scores the truth against itself
# with `takeoff eval` (the tracker that will analyse the clip is not built yet).
# Leaves everything in demo-output/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/apps/takeoff/takeoff
out=demo-output
rm -rf "$out"
"$bin" synth --skill back_tuck_salto --seed 1 --out "$out"
"$bin" info "$out/clip.mp4"
if "$bin" --help | grep -q '^ *eval'; then
  "$bin" eval --truth "$out/truth.json" --result "$out/truth.json"
fi
echo "demo: outputs in $out/ (clip.mp4, camera.json, truth.json, masks/)"
