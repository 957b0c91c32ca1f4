#!/usr/bin/env bash
# `dronerl replay` end to end: route 0 of configs/smoke.yaml flown by the A* agent (no
# checkpoint needed) and drawn to .mp4; ffprobe must read a duration > 0 and frames > 0, and
# the kept trace CSV must have the attitude and range columns (roll, pitch, yaw, range_front,
# range_bottom) with finite values on every row. Skips (77) only without ffmpeg/ffprobe or
# matplotlib, which deploy/install-deps.sh installs.
# Usage: replay_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$(cd "${1:?usage: replay_test.sh SOURCE_DIR BIN_DIR}" && pwd)
bin=${2:?usage: replay_test.sh SOURCE_DIR BIN_DIR}
for tool in ffmpeg ffprobe; do
  command -v "$tool" >/dev/null || { echo "SKIP: no $tool (deploy/install-deps.sh installs ffmpeg)"; exit 77; }
done
PY=${PYTHON:-python3}
[ -n "${PYTHON:-}" ] || [ ! -x /usr/bin/python3 ] || PY=/usr/bin/python3
"$PY" -c 'import matplotlib' 2>/dev/null ||
  { echo "SKIP: $PY has no matplotlib (deploy/install-deps.sh installs python3-matplotlib)"; exit 77; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

start=$(date +%s%N)
"$bin/dronerl" replay --config "$src/configs/smoke.yaml" --agent astar --route 0 \
  --out "$scratch/flight.mp4" --data-dir "$scratch/data"
echo "replay written in $(( ($(date +%s%N) - start) / 1000000 )) ms"

probe=$(ffprobe -v error -select_streams v:0 -count_frames \
  -show_entries stream=nb_read_frames:format=duration -of default=noprint_wrappers=1 \
  "$scratch/flight.mp4")
echo "$probe"
duration=$(echo "$probe" | sed -n 's/^duration=//p')
frames=$(echo "$probe" | sed -n 's/^nb_read_frames=//p')
"$PY" -c 'import sys; d, n = float(sys.argv[1]), int(sys.argv[2]); sys.exit(0 if d > 0 and n > 0 else 1)' \
  "$duration" "$frames" || { echo "FAIL: ffprobe read duration '$duration', frames '$frames'"; exit 1; }

"$PY" - "$scratch/data/trace_astar.csv" <<'PY'
import csv, math, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.DictReader(f))
want = ["route", "t_s", "x", "y", "z", "roll", "pitch", "yaw", "range_front", "range_bottom"]
assert rows, "the trace has no rows"
assert list(rows[0].keys()) == want, f"columns {list(rows[0].keys())}, want {want}"
for i, r in enumerate(rows):
    for k in want[1:]:
        assert math.isfinite(float(r[k])), f"row {i + 1}: {k} = {r[k]}"
print(f"trace: {len(rows)} rows, columns {','.join(want)}, all finite")
PY
echo "PASS"
