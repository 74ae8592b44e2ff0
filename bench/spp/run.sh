#!/usr/bin/env bash
# Benchmarks `sextant spp` on the shared GSI 0759/3040 data against RTKLIB 2.4.3.
# usage: bench/spp/run.sh [path/to/sextant]   (default: target/release/sextant, built if absent)
# Writes bench/spp/results.md; needs python3 with numpy.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-target/release/sextant}
[ -x "$BIN" ] || cargo build --release -p sextant-cli
D=${GNSS_DATA:-../shared/data/gnss/gsi-0759-3040-2005}
R=$D/rtklib
REF0759=-3976219.1880,3382371.6059,3652511.1427
REF3040=-3978241.958,3382840.234,3649900.853
OUT=$(mktemp -d)
timed() { # label, command...: runs and prints wall time in seconds
  local label=$1; shift
  local t0 t1
  t0=$(date +%s.%N); "$@" 2>"$OUT/$label.log"; t1=$(date +%s.%N)
  echo "$label $(echo "$t1 - $t0" | bc)" >>"$OUT/times"
}
timed spp0759 "$BIN" spp --obs "$D/07590920.05o" --nav "$D/07590920.05n" -o "$OUT/spp0759.csv"
timed spp3040 "$BIN" spp --obs "$D/30400920.05o" --nav "$D/30400920.05n" -o "$OUT/spp3040.csv"
timed noatm0759 "$BIN" spp --obs "$D/07590920.05o" --nav "$D/07590920.05n" --iono off --no-tropo -o "$OUT/noatm0759.csv"
timed dgps0759 "$BIN" spp --obs "$D/07590920.05o" --nav "$D/30400920.05n" --base "$D/30400920.05o" --base-pos "$REF3040" --smooth-window 0 -o "$OUT/dgps0759.csv"
timed dgpsdef0759 "$BIN" spp --obs "$D/07590920.05o" --nav "$D/30400920.05n" --base "$D/30400920.05o" --base-pos "$REF3040" -o "$OUT/dgpsdef0759.csv"
timed dgps20_0759 "$BIN" spp --obs "$D/07590920.05o" --nav "$D/30400920.05n" --base "$D/30400920.05o" --base-pos "$REF3040" --smooth-window 20 -o "$OUT/dgps20_0759.csv"
{
  echo "# bench/spp results ($(date -u +%Y-%m-%d), $(basename "$BIN"))"
  echo
  echo "Errors against the reference coordinates (H = horizontal, V = vertical, m); 'vs RTKLIB' ="
  echo "per-epoch 3-D distance between our fix and RTKLIB's at the same epoch, median / max (epochs)."
  echo
  echo "| run | solver | epochs | H RMS | V RMS | H 95 % | V 95 % | vs RTKLIB median / max (n) |"
  echo "|---|---|---|---|---|---|---|---|"
  python3 bench/spp/compare.py "$OUT/spp0759.csv" "$R/A_spp_klob_saas_0759.pos" "$REF0759" "SPP 0759 Klobuchar+Saastamoinen"
  python3 bench/spp/compare.py "$OUT/spp3040.csv" "$R/A_spp_klob_saas_3040.pos" "$REF3040" "SPP 3040 Klobuchar+Saastamoinen"
  python3 bench/spp/compare.py "$OUT/noatm0759.csv" "$R/A_spp_noatm_0759.pos" "$REF0759" "SPP 0759 no atmosphere"
  python3 bench/spp/compare.py "$OUT/dgps0759.csv" "$R/A_dgps_0759_3040.pos" "$REF0759" "DGPS 0759 (base 3040), no smoothing"
  python3 bench/spp/compare.py "$OUT/dgpsdef0759.csv" "$R/A_dgps_0759_3040.pos" "$REF0759" "DGPS 0759, default 100 s smoothing (3 epochs)" --ours-only
  python3 bench/spp/compare.py "$OUT/dgps20_0759.csv" "$R/A_dgps_0759_3040.pos" "$REF0759" "DGPS 0759, Hatch-smoothed (20 epochs)" --ours-only
  echo
  echo "Run time (wall, whole process incl. reading, 120 epochs):"
  echo
  awk '{printf "- %s: %.3f s\n", $1, $2}' "$OUT/times"
  echo
  echo "Epoch summaries (stderr):"
  echo
  for f in spp0759 dgps0759; do echo "- $f: $(head -1 "$OUT/$f.log")"; grep "no fix" "$OUT/$f.log" | sed 's/^/  - /' || true; done
} | tee bench/spp/results.md
rm -rf "$OUT"
