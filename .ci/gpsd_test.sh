#!/usr/bin/env bash
# gpsd integration tests.
# 1. Sextant's NMEA output (`sextant convert NAV.csv -o OUT.nmea`) is written to one end of a
#    socat pseudo-terminal pair at 5 Hz; gpsd (read-only, `-b`) reads the other end, and
#    `gpspipe -w` must report TPVs with our position, speed and track.
# 2. Live: a writer plays a VectorNav ($VNINS + $VNYMR) + NMEA log at 10 Hz into pty pair 1;
#    `sextant live --ahrs` reads it as a serial port, runs the AHRS on the $VNYMR samples and
#    writes NMEA (GGA/RMC/HDT of the fixes with the AHRS heading, THS/HDT per IMU sample) to
#    pty pair 2, read by gpsd.
#    Pair 1 is unplugged (socat killed) and replugged mid-run: the run continues, reports the
#    gap, and gpsd keeps getting our positions.
# Installs gpsd, gpsd-clients and socat with apt-get when missing; prints "skipped" and exits 0
# only if they cannot be installed.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v gpsd >/dev/null || need+=(gpsd)
command -v gpspipe >/dev/null || need+=(gpsd-clients)
command -v socat >/dev/null || need+=(socat)
if ((${#need[@]})); then
  echo "gpsd_test: installing ${need[*]}"
  if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}"; } >/dev/null 2>&1; then
    echo "gpsd_test: skipped (cannot install ${need[*]})"
    exit 0
  fi
fi

cargo build -q -p sextant-cli
SEXTANT=target/debug/sextant
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
[[ -n "${GPSD_TEST_KEEP:-}" ]] && trap - EXIT

# A straight track heading 030° at 3 m/s, absolute GPS time (2024-08-27), 40 points at 5 Hz.
python3 - "$work/nav.csv" <<'PY'
import math, sys
t0 = 1724779800.0 + 18.0  # GPST seconds since 1970
with open(sys.argv[1], "w") as f:
    f.write("t_s,lat_deg,lon_deg,alt_m,vel_n_m_s,vel_e_m_s,vel_d_m_s\n")
    for k in range(40):
        t = 0.2 * k
        n, e = 3.0 * math.cos(math.radians(30)) * t, 3.0 * math.sin(math.radians(30)) * t
        lat = 40.1 + n / 111_000.0
        lon = -88.2 + e / (111_000.0 * math.cos(math.radians(40.1)))
        f.write(f"{t0 + t},{lat:.9f},{lon:.9f},210.0,{3*math.cos(math.radians(30))},{3*math.sin(math.radians(30))},0.0\n")
PY
"$SEXTANT" convert "$work/nav.csv" -o "$work/out.nmea" --talker GN 2>/dev/null

socat pty,raw,echo=0,link="$work/A" pty,raw,echo=0,link="$work/B" 2>/dev/null &
pids+=($!)
for _ in $(seq 50); do [[ -e "$work/B" && -e "$work/A" ]] && break; sleep 0.1; done
port=$((29000 + RANDOM % 900))
gpsd -N -n -b -S "$port" -F "$work/gpsd.sock" "$work/B" 2>"$work/gpsd.log" &
pids+=($!)
sleep 1
# Writer: the NMEA log at 5 Hz (GGA + RMC + HDT per epoch), repeated.
(
  for _ in 1 2 3; do
    while IFS= read -r line; do
      printf '%s\r\n' "${line%$'\r'}"
      [[ "$line" == \$GNRMC* ]] && sleep 0.2
    done <"$work/out.nmea"
  done >"$work/A"
) &
pids+=($!)
timeout 20 gpspipe -w -n 40 "localhost:$port" >"$work/pipe.json" 2>/dev/null || true

python3 - "$work/pipe.json" "$work/nav.csv" <<'PY'
import json, sys, math
tpvs = []
for line in open(sys.argv[1]):
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("class") == "TPV" and "lat" in m and m.get("mode", 0) >= 2:
        tpvs.append(m)
if not tpvs:
    sys.exit("gpsd_test: FAILED: gpspipe reported no TPV with a position")
rows = [l.strip().split(",") for l in open(sys.argv[2]).readlines()[1:]]
pts = [(float(r[1]), float(r[2])) for r in rows]
bad = 0
for m in tpvs:
    d = min(math.hypot(m["lat"] - la, (m["lon"] - lo) * math.cos(math.radians(la))) for la, lo in pts)
    if d > 1e-6:
        bad += 1
    if "speed" in m and abs(m["speed"] - 3.0) > 0.01:
        sys.exit(f"gpsd_test: FAILED: speed {m['speed']} m/s, expected 3.0")
    if "track" in m and abs(m["track"] - 30.0) > 0.05:
        sys.exit(f"gpsd_test: FAILED: track {m['track']} deg, expected 30.0")
if bad:
    sys.exit(f"gpsd_test: FAILED: {bad} of {len(tpvs)} TPV positions are not ours")
m = tpvs[-1]
print(f"gpsd_test: ok: {len(tpvs)} TPV reports, last lat {m['lat']} lon {m['lon']} "
      f"speed {m.get('speed')} m/s track {m.get('track')} deg time {m.get('time')}")
PY

# ---- 2. live mode with unplug / replug -------------------------------------------------
"$SEXTANT" convert "$work/nav.csv" -o "$work/ins.vna" 2>/dev/null
python3 - "$work/ins.vna" "$work/play.log" <<'PY'
import sys
ymr = "$VNYMR,+104.977,+004.548,-001.276,-00.8012,-02.7376,+01.0070,+00.837,+00.235,-10.414,-00.002081,-00.001151,+00.002113*61"
gsv = "$GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00*74"
with open(sys.argv[2], "w") as f:
    for rep in range(4):
        for line in open(sys.argv[1]):
            f.write(line.strip() + "\r\n" + ymr + "\r\n" + gsv + "\r\n")
PY
socat pty,raw,echo=0,link="$work/A1" pty,raw,echo=0,link="$work/B1" 2>/dev/null &
socat1=$!
pids+=($socat1)
socat pty,raw,echo=0,link="$work/A2" pty,raw,echo=0,link="$work/B2" 2>/dev/null &
pids+=($!)
for _ in $(seq 50); do [[ -e "$work/B1" && -e "$work/B2" ]] && break; sleep 0.1; done
port2=$((port + 1))
gpsd -N -n -b -S "$port2" -F "$work/gpsd2.sock" "$work/B2" 2>"$work/gpsd2.log" &
pids+=($!)
"$SEXTANT" live -i "serial:$work/B1:115200:8N1" --ahrs --rate-hz 10 -o "nmea=serial:$work/A2:115200" \
  -o "csv=$work/live.csv" --record "$work/live.sxraw" --duration-s 14 --status 2>"$work/live.err" &
live=$!
pids+=($live)
# Writer: 10 Hz, reopening the pty when it is replugged.
python3 - "$work/play.log" "$work/A1" <<'PY' &
import sys, time, os
lines = open(sys.argv[1], newline="").read().split("\r\n")
groups = [lines[i:i + 3] for i in range(0, len(lines) - 1, 3)]
t_end = time.time() + 12
k = 0
while time.time() < t_end:
    try:
        # O_WRONLY without O_CREAT: while unplugged the link is gone and open fails.
        with os.fdopen(os.open(sys.argv[2], os.O_WRONLY | os.O_NOCTTY), "w", newline="") as f:
            while time.time() < t_end:
                f.write("\r\n".join(groups[k % len(groups)]) + "\r\n")
                f.flush()
                k += 1
                time.sleep(0.1)
    except OSError:
        time.sleep(0.1)
PY
pids+=($!)
sleep 4
kill "$socat1"; wait "$socat1" 2>/dev/null || true      # unplug
sleep 1.5
rm -f "$work/A1" "$work/B1"
socat pty,raw,echo=0,link="$work/A1" pty,raw,echo=0,link="$work/B1" 2>/dev/null &   # replug
pids+=($!)
timeout 12 gpspipe -w -n 60 "localhost:$port2" >"$work/pipe2.json" 2>/dev/null || true
wait "$live" || { echo "gpsd_test: FAILED: sextant live exited with an error"; cat "$work/live.err"; exit 1; }
grep -q "back after a gap" "$work/live.err" || { echo "gpsd_test: FAILED: live did not report the gap"; cat "$work/live.err"; exit 1; }
python3 - "$work/pipe2.json" "$work/live.csv" <<'PY'
import json, sys
tpvs = [m for m in (json.loads(l) for l in open(sys.argv[1]) if l.startswith("{"))
        if m.get("class") == "TPV" and "lat" in m]
if len(tpvs) < 5:
    sys.exit(f"gpsd_test: FAILED: live: only {len(tpvs)} TPVs reached gpsd")
if not all(abs(m["lat"] - 40.1) < 1e-3 and abs(m["lon"] + 88.2) < 1e-3 for m in tpvs):
    sys.exit("gpsd_test: FAILED: live: TPV positions are not ours")
rows = len(open(sys.argv[2]).readlines()) - 1
print(f"gpsd_test: ok: live: {len(tpvs)} TPVs through sextant live -> pty -> gpsd, {rows} solutions, gap survived")
PY
grep -E "gap|solutions_written|imu_rate_hz" "$work/live.err" | sed 's/^/gpsd_test: /'
# The recorded raw input replays to the same CSV bit for bit.
"$SEXTANT" live --replay "$work/live.sxraw" --ahrs --rate-hz 10 -o "csv=$work/replay.csv" 2>/dev/null
cmp "$work/live.csv" "$work/replay.csv" && echo "gpsd_test: ok: replay of the live recording is bit-identical"
