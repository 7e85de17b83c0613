#!/usr/bin/env bash
# `takeoff analyze` on the real clip of ../shared/data/real/sports2d-demo/
# (docs/real_footage.md): once with the default cue (MoveNet lightning when
# installed) and once with --cue none, then per-frame status counts and a
# table per stretch of the clip (what the README there describes by eye):
# frames tracked / lost / initialising, mean confidence, where the tracked
# pelvis is in the image (the man on the box is above row 450 until the
# take-off; the woman walks across below it) and the fitted lower ankle's height.
# There is no truth for this clip: the table says what the tracker did, not
# how right it was.
# Usage: bench/real_footage.sh [VIDEO] [TAKEOFF_BINARY] [OUT]
#        (defaults: ../shared/data/real/sports2d-demo/demo.mp4,
#         build/apps/takeoff/takeoff, /tmp/real-footage)
set -euo pipefail
cd "$(dirname "$0")/.."
video=${1:-../shared/data/real/sports2d-demo/demo.mp4}
bin=${2:-build/apps/takeoff/takeoff}
out=${3:-/tmp/real-footage}
[[ -f $video ]] || { echo "no video at $video" >&2; exit 3; }
[[ -x $bin ]] || { echo "no takeoff binary at $bin (build it first)" >&2; exit 3; }
mkdir -p "$out"

for cue in auto none; do
  start=$(date +%s.%N)
  "$bin" --quiet analyze "$video" --out "$out/cue-$cue" --cue "$cue" --no-report --no-history \
    2>"$out/cue-$cue.err" || { echo "cue $cue: analyze failed: $(tail -1 "$out/cue-$cue.err")"; continue; }
  end=$(date +%s.%N)
  python3 - "$out/cue-$cue/analysis.json" "$cue" "$start" "$end" <<'EOF'
import json, sys
from collections import Counter
path, cue = sys.argv[1], sys.argv[2]
seconds = float(sys.argv[4]) - float(sys.argv[3])
a = json.load(open(path))
frames = a["frames"]
names = a["keypoints"]
pelvis, l_ankle, r_ankle = names.index("pelvis"), names.index("l_ankle"), names.index("r_ankle")
counts = Counter(f["status"] for f in frames)
pose = a["camera"].get("pose") or {}
print(f"== cue {cue}: {len(frames)} frames, {counts['tracked']} tracked, {counts['lost']} lost, "
      f"{counts['initialising']} initialising; {len(a['jumps'])} jump(s); {seconds:.0f} s wall")
print(f"   camera height {pose.get('height_m', float('nan')):.2f} m (estimated unless camera.json), "
      f"athlete {a['athlete']['height_m']:.2f} m")
letters = {"tracked": "T", "lost": "L", "initialising": "i"}
line = "".join(letters.get(f["status"], "?") for f in frames)
for i in range(0, len(line), 60):
    print(f"   {i:4d} {line[i:i + 60]}")
stretches = [("jumping jacks on the box", 0, 149), ("before the take-off", 150, 169),
             ("airborne (somersault)", 170, 188), ("landing", 189, 199), ("on the grass", 200, len(frames) - 1)]
print(f"   {'stretch':26s} {'frames':>9s} {'T':>4s} {'L':>4s} {'i':>4s} {'conf':>5s} {'pelvis px (x, y)':>17s} {'ankle z m':>9s}")
for name, a0, a1 in stretches:
    part = [f for f in frames if a0 <= f["frame"] <= a1]
    if not part:
        continue
    c = Counter(f["status"] for f in part)
    tracked = [f for f in part if f["status"] == "tracked"]
    if tracked:
        conf = sum(f["confidence"] for f in tracked) / len(tracked)
        px = sum(f["keypoints_2d"][pelvis][0] for f in tracked) / len(tracked)
        py = sum(f["keypoints_2d"][pelvis][1] for f in tracked) / len(tracked)
        feet = sum(min(f["keypoints_3d"][l_ankle][2], f["keypoints_3d"][r_ankle][2]) for f in tracked) / len(tracked)
        extra = f"{conf:5.2f} {f'({px:.0f}, {py:.0f})':>17s} {feet:9.2f}"
    else:
        extra = f"{'-':>5s} {'-':>17s} {'-':>9s}"
    print(f"   {name:26s} {f'{a0}-{a1}':>9s} {c['tracked']:4d} {c['lost']:4d} {c['initialising']:4d} {extra}")
EOF
done
