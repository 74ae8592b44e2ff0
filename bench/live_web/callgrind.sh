#!/usr/bin/env bash
# Instruction count of the pipeline's thread (the main thread, which decodes, filters, writes
# and builds the dashboard's views) for the shared walk replayed as fast as possible through
# the GNSS/INS, without --web and with --web and 50 viewers (bench/live_web/viewers.mjs)
# connected before the start: valgrind's callgrind with one count per thread, so the server's
# thread and the viewers (other processes) are not counted, and the count does not depend on
# the machine's load. Under callgrind the run is some 50 times slower, so the dashboard (at most
# 20 views per wall-clock second) publishes some 50 times more views per IMU sample than it
# would natively: the difference is an upper bound of the viewers' cost to the pipeline.
# Usage: bench/live_web/callgrind.sh [path/to/sextant]   (from the repository root)
set -euo pipefail
BIN=${1:-target/release/sextant}
VIEWERS=50
# shellcheck source=bench/live_web/walk_replay.sh
source "$(dirname "$0")/walk_replay.sh"
cg=(valgrind --tool=callgrind --separate-threads=yes --dump-instr=no)

# Instructions of the main thread (thread 1) of the callgrind run whose files start with $1.
main_ir() { awk '/^totals:/ {print $2}' "$1"-01; }

echo "load before: $(cat /proc/loadavg)"
"${cg[@]}" --callgrind-out-file="$work/plain" "$BIN" "${run[@]}" 2>"$work/plain.err"
"${cg[@]}" --callgrind-out-file="$work/web" "$BIN" "${run[@]}" --web 127.0.0.1:0 \
  --web-wait-viewers "$VIEWERS" 2>"$work/web.err" &
pid=$!
for _ in $(seq 600); do grep -q 'dashboard on' "$work/web.err" 2>/dev/null && break; sleep 0.1; done
url=$(grep -o 'http://[^ ]*' "$work/web.err" | head -1)
node bench/live_web/viewers.mjs "$url" "$VIEWERS" 600 >"$work/viewers.json" &
npid=$!
wait "$pid"
sleep 1
kill -TERM "$npid" 2>/dev/null || true
wait "$npid"
p=$(main_ir "$work/plain") w=$(main_ir "$work/web")
samples=$(grep -o 'imu_samples=[0-9]*' "$work/plain.err" | head -1 | cut -d= -f2)
python3 - "$p" "$w" "$samples" "$work/viewers.json" <<'PY'
import json, sys
p, w, n = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
v = json.load(open(sys.argv[4]))["views"]
print(f"pipeline thread instructions, {n} IMU samples: no viewers {p:,} ({p / n:.0f} per sample), "
      f"{len(v)} viewers {w:,} ({w / n:.0f} per sample): {100 * (w / p - 1):+.2f} %; "
      f"views per viewer {min(v)}..{max(v)}")
PY
echo "load after: $(cat /proc/loadavg)"
