#!/usr/bin/env bash
# `sextant live --web` with 50 dashboard viewers on loopback (bench/live_web/viewers.mjs):
#  1. throughput: the shared walk replayed through the GNSS/INS as fast as possible, IMU
#     samples per CPU second of the pipeline's thread (`run_cpu_s` of the summary, from
#     /proc/thread-self/schedstat: decoding, filter, outputs and building the dashboard's
#     views; the views' serialization and fan-out run on the server's own thread, and unlike
#     wall time it does not count the CPU the viewers and other processes take), REPEATS pairs
#     of runs without --web and with --web and 50 viewers connected before the start,
#     interleaved in ABBA order (plain, web, web, plain, …) so that a drift in the machine's
#     load falls on both alike; the medians are compared, the quartiles printed. With two or
#     more CPUs, sextant runs on the first and the viewers on the others (taskset), so the
#     viewers' work does not share the pipeline's core and caches;
#  2. soak: the same replay paced to last SOAK_S seconds with 50 viewers, the server's resident
#     memory sampled every 5 s (first sample after 10 % of the soak against the largest later),
#     and the views each viewer got.
# Usage: bench/live_web/run.sh [SOAK_S (default 600)] [path/to/sextant]   (from the repo root;
# REPEATS=N pairs, default 9; THROUGHPUT_ONLY=1 skips the soak)
# Wall-clock numbers: run on an idle machine, or state the load (printed: loadavg).
set -euo pipefail
SOAK_S=${1:-600}
BIN=${2:-target/release/sextant}
REPEATS=${REPEATS:-9}
VIEWERS=50
WALK_S=134 # the walk's duration
# shellcheck source=bench/live_web/walk_replay.sh
source "$(dirname "$0")/walk_replay.sh"

rate() { # samples per second of $2 (run_cpu_s or run_wall_s), from a summary on stderr
  local samples secs
  samples=$(grep -o 'imu_samples=[0-9]*' "$1" | head -1 | cut -d= -f2)
  secs=$(grep -o "$2=[0-9.]*" "$1" | cut -d= -f2)
  python3 -c "print(f'{$samples / $secs:.0f}')"
}
median() { python3 -c "import statistics,sys; print(f'{statistics.median(map(float, sys.argv[1:])):.0f}')" "$@"; }
url_of() { # waits for the dashboard line of a run's stderr
  for _ in $(seq 100); do
    if grep -q 'dashboard on' "$1" 2>/dev/null; then grep -o 'http://[^ ]*' "$1" | head -1; return; fi
    sleep 0.1
  done
  echo "no dashboard line in $1" >&2; exit 1
}

quartiles() { python3 -c "import statistics,sys; v=list(map(float, sys.argv[1:])); q=statistics.quantiles(v, n=4) if len(v) > 1 else None; print(f'{q[0]:.0f}..{q[2]:.0f}' if q else '-')" "$@"; }
# sextant on CPU 0, the viewers on the others, when there are others.
if [ "$(nproc)" -ge 2 ] && command -v taskset >/dev/null; then
  on_pipeline_cpu=(taskset -c 0) on_viewer_cpus=(taskset -c "1-$(($(nproc) - 1))")
else
  on_pipeline_cpu=() on_viewer_cpus=()
fi

plain_run() {
  "${on_pipeline_cpu[@]}" "$BIN" "${run[@]}" 2>"$work/plain.err"
  plain+=("$(rate "$work/plain.err" run_cpu_s)")
  plain_wall+=("$(rate "$work/plain.err" run_wall_s)")
}
web_run() {
  "${on_pipeline_cpu[@]}" "$BIN" "${run[@]}" --web 127.0.0.1:0 --web-wait-viewers "$VIEWERS" 2>"$work/web.err" &
  pid=$!
  url=$(url_of "$work/web.err")
  "${on_viewer_cpus[@]}" node bench/live_web/viewers.mjs "$url" "$VIEWERS" 120 >"$work/viewers.json" &
  npid=$!
  wait "$pid"
  sleep 1
  kill -TERM "$npid" 2>/dev/null || true
  wait "$npid"
  web+=("$(rate "$work/web.err" run_cpu_s)")
  web_wall+=("$(rate "$work/web.err" run_wall_s)")
}

echo "load before: $(cat /proc/loadavg); pinning: ${on_pipeline_cpu[*]:-none} / ${on_viewer_cpus[*]:-none}"
plain=() web=() plain_wall=() web_wall=()
for k in $(seq "$REPEATS"); do
  if [ $((k % 2)) -eq 1 ]; then plain_run; web_run; else web_run; plain_run; fi
  echo "pair $k: samples per CPU s (per wall s): no viewers ${plain[-1]} (${plain_wall[-1]}), $VIEWERS viewers ${web[-1]} (${web_wall[-1]}); viewers: $(python3 -c 'import json,sys; v=json.load(open(sys.argv[1])); w=v["views"]; print(str(min(w)) + ".." + str(max(w)) + " views each, " + str(v["refused"]) + " refused")' "$work/viewers.json")"
done
p=$(median "${plain[@]}") w=$(median "${web[@]}")
echo "throughput (median of $REPEATS, samples per CPU second of the pipeline thread; quartiles): no viewers $p ($(quartiles "${plain[@]}")), $VIEWERS viewers $w ($(quartiles "${web[@]}")): $(python3 -c "print(f'{100 * ($w / $p - 1):+.1f}')") %"
echo "wall-time rate (median): no viewers $(median "${plain_wall[@]}"), $VIEWERS viewers $(median "${web_wall[@]}")"
if [ -n "${THROUGHPUT_ONLY:-}" ]; then
  echo "load after: $(cat /proc/loadavg)"
  exit 0
fi

speed=$(python3 -c "print($WALK_S / $SOAK_S)")
"$BIN" "${run[@]}" --replay-speed "$speed" --web 127.0.0.1:0 --web-wait-viewers "$VIEWERS" 2>"$work/soak.err" &
pid=$!
url=$(url_of "$work/soak.err")
"${on_viewer_cpus[@]}" node bench/live_web/viewers.mjs "$url" "$VIEWERS" $((SOAK_S + 60)) >"$work/soak_viewers.json" &
npid=$!
rss=()
while kill -0 "$pid" 2>/dev/null; do
  rss+=("$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)")
  sleep 5
done
sleep 1
kill -TERM "$npid" 2>/dev/null || true
wait "$npid"
python3 - "$SOAK_S" "$work/soak_viewers.json" "${rss[@]}" <<'PY'
import json, sys
soak_s, viewers = float(sys.argv[1]), json.load(open(sys.argv[2]))
rss = [int(x) for x in sys.argv[3:] if x]
first = rss[max(1, len(rss) // 10)]
print(f"soak {soak_s:.0f} s: RSS {first} KiB at 10 %, max after {max(rss[len(rss) // 10:])} KiB, last {rss[-1]} KiB ({len(rss)} samples every 5 s)")
print("soak RSS by minute (KiB): " + " ".join(str(r) for r in rss[::12]))
v = viewers["views"]
print(f"soak viewers: {len(v)} connected, {viewers['refused']} refused, views per viewer {min(v)}..{max(v)}")
PY
grep -E 'web: viewer (refused|[0-9]+ dropped)' "$work/soak.err" || echo "no viewer dropped or refused"
echo "load after: $(cat /proc/loadavg)"
