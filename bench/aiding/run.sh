#!/usr/bin/env bash
# Aiding-sensor benchmark: each scenario of examples/scenarios/ with its GNSS outage, over
# several seeds: simulate, `sextant ins --aiding` with bench/aiding/ins_<scenario>.toml and
# the outage dropped (--drop-gnss), then bench/aiding/score.py. Prints one line per run and
# the mean and worst of each scenario: horizontal error as % of the distance travelled in the
# outage, and the wind error (UAV).
#
# usage: bench/aiding/run.sh [SEXTANT_BINARY] [SEEDS]   (from the repository root; default
#        target/release/sextant, 5 seeds). Writes into a temporary folder.
set -euo pipefail
bin=${1:-target/release/sextant}
seeds=${2:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# scenario, profile, outage start:end (s), IMU-sample output rate (Hz)
cases=(
  "car_odometer car 220:520 10"
  "uav_wind uav 240:360 10"
  "auv_dvl boat 150:1950 5"
)
for c in "${cases[@]}"; do
  read -r name profile window rate <<<"$c"
  results=()
  for ((k = 1; k <= seeds; k++)); do
    d="$work/$name-$k"
    "$bin" simulate "examples/scenarios/$name.toml" -o "$d" --seed "$k" --quiet
    "$bin" ins --imu "$d/imu.csv" --gnss "$d/gnss.csv" --aiding "$d/aiding.csv" \
      --profile "$profile" --config "bench/aiding/ins_$name.toml" --drop-gnss "$window" \
      --rate-hz "$rate" -o "$d/nav.csv" --json >"$d/summary.json"
    line=$(python3 bench/aiding/score.py "$d/nav.csv" "$d/truth.csv" "${window%:*}" \
      "${window#*:}" "$d/summary.json" "examples/scenarios/$name.toml")
    echo "$name seed $k: $line"
    results+=("$line")
  done
  printf '%s\n' "${results[@]}" | python3 bench/aiding/score.py --summary "$name"
done
