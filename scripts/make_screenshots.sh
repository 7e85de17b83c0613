#!/usr/bin/env bash
# Makes the README's pictures of the coach outputs from a synthetic clip:
#   docs/images/report.png    headless Chromium's screenshot of report.html
#   docs/images/overlay.png   the overlay video's frame at mid-flight
# Usage: scripts/make_screenshots.sh [BUILD_DIR]   (default build/; needs chromium and ffmpeg)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
takeoff="$build/apps/takeoff/takeoff"
work=out/report/screenshots
[[ -x "$takeoff" ]] || { echo "make_screenshots: no $takeoff (build first)" >&2; exit 1; }
command -v chromium >/dev/null || { echo "make_screenshots: chromium missing (scripts/setup.sh)" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work" docs/images
"$takeoff" -q synth --skill split_leap --seed 5 --size 320x240 --no-masks --out "$work/clip"
"$takeoff" -q biomech --poses "$work/clip/truth.json" --out "$work/clip/analysis.json"
"$takeoff" -q report --analysis "$work/clip/analysis.json" --video "$work/clip/clip.mp4" \
  --out "$work/out" --no-history --athlete-name "Synthetic athlete" --date 2026-01-01T10:00

chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
  --user-data-dir="$PWD/$work/profile" --window-size=1100,2400 \
  --screenshot="$PWD/docs/images/report.png" "file://$PWD/$work/out/report.html" >/dev/null 2>&1

# Mid-flight of the first jump (the first takeoff_frame and landing_frame of the file).
takeoff_frame=$(grep -m1 -o '"takeoff_frame": *[0-9]*' "$work/clip/analysis.json" | grep -o '[0-9]*$')
landing_frame=$(grep -m1 -o '"landing_frame": *[0-9]*' "$work/clip/analysis.json" | grep -o '[0-9]*$')
frame=$(((takeoff_frame + landing_frame) / 2))
ffmpeg -loglevel error -y -i "$work/out/overlay.mp4" -vf "select=eq(n\,$frame)" -frames:v 1 \
  docs/images/overlay.png
echo "make_screenshots: docs/images/report.png, docs/images/overlay.png (overlay frame $frame)"
