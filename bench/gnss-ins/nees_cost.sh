#!/usr/bin/env bash
# Instruction count of `sextant ins` on the car scenario of nees.py (one 108 s run, 10.8 k IMU
# samples), with the car profile (mounting found and estimated: the vehicle attitude σ folds the
# mounting covariance in at every solution) and without a profile (no mounting: the σ in the
# heading frame only), for two binaries side by side (callgrind; independent of the load); each
# also with `--smooth` (the smoother folds the smoothed mounting covariance in at every output
# row).
#
#   bash bench/gnss-ins/nees_cost.sh OLD_BINARY NEW_BINARY
set -euo pipefail
old=${1:?old binary}
new=${2:?new binary}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$new" simulate "$here/nees_car.toml" -o "$tmp/sim" --seed 1 --quiet
printf 'profile = "car"\nimu_grade = "industrial"\n' >"$tmp/car.toml"
printf 'imu_grade = "industrial"\n' >"$tmp/plain.toml"
for cfg in car plain; do
    for pass in filter smoother; do
        flag=()
        [[ $pass == smoother ]] && flag=(--smooth)
        for bin in "$old" "$new"; do
            n=$(valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$bin" ins --imu "$tmp/sim/imu.csv" \
                --gnss "$tmp/sim/gnss.csv" --config "$tmp/$cfg.toml" -o "$tmp/nav.csv" --quiet "${flag[@]}" 2>&1 |
                sed -n 's/.*Collected : //p')
            echo "$cfg $pass $bin $n instructions"
        done
    done
done
