#!/usr/bin/env bash
# Browser tests of the HTML reports: builds one report per run kind with the given sextant
# binary (default target/release/sextant) on the shared data, a simulated IMU tumble
# (tools/browser/tumble_csv.mjs) and a simulated one-hour car drive, and opens each in headless
# Chromium (tools/browser/report_test.mjs: zero console errors, every panel drawn, still drawn
# after a zoom, file size and load time). Screenshots go
# to target/report-screenshots/, the measurements (one JSON line per report) to
# target/report-screenshots/measurements.jsonl. Run from anywhere; needs ../shared beside the
# repository and .ci/browser_setup.sh done (CI runs it just before).
set -euo pipefail
cd "$(dirname "$0")/.."
S="$(realpath "${1:-target/release/sextant}")"
WALK=../shared/data/real/rtklibexplorer-walk_0827/sextant-csv
OUT=target/report-test
SHOTS=target/report-screenshots
rm -rf "$OUT"
mkdir -p "$OUT" "$SHOTS"
: >"$SHOTS/measurements.jsonl"
check() { node tools/browser/report_test.mjs "$@" | tee -a "$SHOTS/measurements.jsonl"; }

# Seconds of wall-clock time a command takes (to the millisecond).
seconds() {
  local start end
  start=$(date +%s.%N)
  "$@"
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "%.3f", $2 - $1}'
}

# INS on the shared walk, smoothed; the report written by the run, and again by
# `sextant report` from the files alone (its time is the report's own cost).
"$S" ins --profile pedestrian --imu "$WALK/imu.csv" --gnss "$WALK/gnss.csv" \
  -o "$OUT/walk_nav.csv" --smooth --quiet --html "$OUT/walk_ins.html"
check "$OUT/walk_ins.html" ins_walk --min-panels 16
t=$(seconds "$S" report --nav "$OUT/walk_nav.csv" --gnss "$WALK/gnss.csv" --imu "$WALK/imu.csv" \
  -o "$OUT/walk_report.html")
echo "{\"name\":\"report_walk_write\",\"seconds\":$t}" | tee -a "$SHOTS/measurements.jsonl"
awk -v t="$t" 'BEGIN { exit !(t <= 1.0) }' || { echo "sextant report on the walk took $t s (> 1 s)"; exit 1; }
check "$OUT/walk_report.html" report_walk --min-panels 9

# AHRS on a BROAD trial.
"$S" ahrs ../shared/data/broad/01_undisturbed_slow_rotation_A.csv -o "$OUT/att.csv" \
  --html "$OUT/ahrs.html"
check "$OUT/ahrs.html" ahrs --min-panels 5
# With online hard iron, on the trial with a magnet carried 1 cm from the sensor.
"$S" ahrs ../shared/data/broad/32_disturbed_attached_magnet_1cm.csv -o "$OUT/att_hard_iron.csv" \
  --config bench/broad/hard_iron.toml --html "$OUT/ahrs_hard_iron.html"
check "$OUT/ahrs_hard_iron.html" ahrs_hard_iron --min-panels 6 --panel "Online hard iron"

# SPP on the GSI station.
GSI=../shared/data/gnss/gsi-0759-3040-2005
"$S" spp --obs "$GSI/07590920.05o" --nav "$GSI/07590920.05n" -o "$OUT/pos.csv" \
  --html "$OUT/spp.html" 2>/dev/null
check "$OUT/spp.html" spp --min-panels 5

# Allan deviation of a simulated 2 h static log.
"$S" simulate examples/scenarios/static_2h.toml -o "$OUT/static" >/dev/null
"$S" allan "$OUT/static/imu.csv" --html "$OUT/allan.html" >/dev/null
check "$OUT/allan.html" allan --min-panels 3

# Magnetometer calibration of the real full-sphere record.
"$S" calibrate mag ../shared/data/real/hmc5883l-full-sphere/mag.csv -o "$OUT/mag.toml" \
  --html "$OUT/calibrate.html" 2>/dev/null
check "$OUT/calibrate.html" calibrate --min-panels 5

# IMU tumble calibration of a simulated 18-orientation record (tools/browser/tumble_csv.mjs).
node tools/browser/tumble_csv.mjs "$OUT/tumble.csv"
"$S" calibrate imu "$OUT/tumble.csv" -o "$OUT/imu_cal.toml" --quiet --html "$OUT/calibrate_imu.html"
check "$OUT/calibrate_imu.html" calibrate_imu --min-panels 4

# INS on the walk with the scale factors and lever arm estimated and the time offset: their
# panels are drawn (the run above has one-line notes in their place).
printf 'estimate_scale_factors = true\nestimate_lever_arm = true\n' >"$OUT/estimates.toml"
"$S" ins --profile pedestrian --config "$OUT/estimates.toml" --estimate-time-offset \
  --imu "$WALK/imu.csv" --gnss "$WALK/gnss.csv" -o "$OUT/walk_est_nav.csv" --quiet \
  --html "$OUT/walk_estimates.html"
check "$OUT/walk_estimates.html" ins_walk_estimates --min-panels 16

# Tightly coupled on a simulated car (raw pseudoranges and Doppler): the per-satellite
# innovation panels are there and drawn.
"$S" simulate examples/scenarios/gnss_raw.toml -o "$OUT/raw" --seed 1 >/dev/null
"$S" ins --imu "$OUT/raw/imu.csv" --gnss-raw "$OUT/raw/gnss_raw.csv" \
  --nav examples/scenarios/data/07590920.05n --coupling tight --profile car \
  -o "$OUT/raw/nav.csv" --quiet --html "$OUT/tight.html"
check "$OUT/tight.html" ins_tight --min-panels 12 --panel "Pseudorange innovation per satellite" \
  --panel "Range-rate (Doppler) innovation per satellite"

# Dual-antenna headings on the simulated drone survey: the heading innovation panel.
"$S" simulate examples/scenarios/drone_survey.toml -o "$OUT/drone" --seed 1 >/dev/null
printf 'heading_baseline_b_m = [0.5, 0.0, 0.0]\n' >"$OUT/heading.toml"
"$S" ins --config "$OUT/heading.toml" --imu "$OUT/drone/imu.csv" --gnss "$OUT/drone/gnss.csv" \
  --heading "$OUT/drone/dual_antenna.csv" -o "$OUT/drone/nav.csv" --quiet --html "$OUT/heading.html"
check "$OUT/heading.html" ins_heading --min-panels 12 --panel "Dual-antenna heading innovation"

# One hour at 100 Hz: size and load to the last chart drawn.
"$S" simulate tools/browser/report_car_1h.toml -o "$OUT/car" --seed 1 >/dev/null
"$S" ins --profile car --imu "$OUT/car/imu.csv" --gnss "$OUT/car/gnss.csv" --truth "$OUT/car/truth.csv" \
  -o "$OUT/car/nav.csv" --smooth --quiet --html "$OUT/car_1h.html" >/dev/null
check "$OUT/car_1h.html" car_1h --min-panels 11 --max-bytes 5000000 --max-ready-ms 2000
echo "report browser tests: ok"
