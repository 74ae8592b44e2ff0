#!/usr/bin/env bash
# CPU time of the dashboard server per view, with 0 and with 50 viewers
# (bench/live_web/viewers.mjs): the shared walk replayed through the GNSS/INS at SPEED times its
# pace (default 6: about 22 s, some 450 views at 20 Hz), `server_cpu_s` and `views_sent` of
# the run's `web:` line (the CPU time of the server's threads over their life, from Linux's
# per-thread schedstat, so the load of other processes does not count). The difference of the
# two runs per view is what 50 viewers cost per view (it includes accepting the 50 and sending
# each its first event, a one-off spread over the views). sextant on CPU 0, the viewers on the
# others, as in run.sh.
# Usage: bench/live_web/server_cpu.sh [path/to/sextant] [SPEED]   (from the repository root;
# REPEATS=N runs of each, default 3, medians)
set -euo pipefail
BIN=${1:-target/release/sextant}
SPEED=${2:-6}
REPEATS=${REPEATS:-3}
VIEWERS=50
# shellcheck source=bench/live_web/walk_replay.sh
source "$(dirname "$0")/walk_replay.sh"
if [ "$(nproc)" -ge 2 ] && command -v taskset >/dev/null; then
  on_pipeline_cpu=(taskset -c 0) on_viewer_cpus=(taskset -c "1-$(($(nproc) - 1))")
else
  on_pipeline_cpu=() on_viewer_cpus=()
fi
field() { grep -o "$2=[0-9.]*" "$1" | tail -1 | cut -d= -f2; }

one() { # $1: viewers; prints "cpu_s views"
  local err="$work/cpu.err"
  if [ "$1" -eq 0 ]; then
    "${on_pipeline_cpu[@]}" "$BIN" "${run[@]}" --replay-speed "$SPEED" --web 127.0.0.1:0 2>"$err"
  else
    "${on_pipeline_cpu[@]}" "$BIN" "${run[@]}" --replay-speed "$SPEED" --web 127.0.0.1:0 \
      --web-wait-viewers "$1" 2>"$err" &
    local pid=$!
    for _ in $(seq 100); do grep -q 'dashboard on' "$err" 2>/dev/null && break; sleep 0.1; done
    "${on_viewer_cpus[@]}" node bench/live_web/viewers.mjs "$(grep -o 'http://[^ ]*' "$err" | head -1)" \
      "$1" 300 >"$work/viewers.json" &
    local npid=$!
    wait "$pid"
    kill -TERM "$npid" 2>/dev/null || true
    wait "$npid"
  fi
  echo "$(field "$err" server_cpu_s) $(field "$err" views_sent)"
}

echo "load before: $(cat /proc/loadavg)"
python3 - "$VIEWERS" "$(for _ in $(seq "$REPEATS"); do one 0; one "$VIEWERS"; done)" <<'PY'
import statistics, sys
n, runs = int(sys.argv[1]), [tuple(map(float, l.split())) for l in sys.argv[2].splitlines()]
zero, full = runs[0::2], runs[1::2]
def per_view(rs): return statistics.median(c / v * 1e6 for c, v in rs)
for name, rs in (("0 viewers", zero), (f"{n} viewers", full)):
    print(f"{name}: server CPU " + ", ".join(f"{c:.3f} s / {v:.0f} views" for c, v in rs)
          + f"; median {per_view(rs):.1f} µs per view")
d = per_view(full) - per_view(zero)
print(f"{n} viewers cost {d:.1f} µs of server CPU per view ({d / n:.2f} µs per viewer per view)")
PY
echo "load after: $(cat /proc/loadavg)"
