#!/usr/bin/env bash
# Instructions executed (valgrind's callgrind, total Ir) by a tightly coupled `ins` run on one
# seed of bench/constellation/galileo_drag.toml (GPS + Galileo, the Galileo drag-off), for each
# binary given: the cost of the constellation-consistency monitor, as a count that does not
# drift with the machine's load (compare main's binary with a branch's). Run from the
# repository root:
#
#   bash bench/constellation/callgrind.sh BIN [BIN…]
#
# The data are simulated once with the last binary (seed 1; a binary without
# [[gnss_raw.spoofing]] cannot read the scenario, so give the branch's last). Prints one line per binary: its
# path and the total instruction count.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"${@: -1}" simulate bench/constellation/galileo_drag.toml -o "$work/sim" --seed 1 --quiet
for bin in "$@"; do
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" ins --quiet \
        --coupling tight --profile car --imu "$work/sim/imu.csv" \
        --gnss-raw "$work/sim/gnss_raw.csv" --nav bench/constellation/walk_0827.nav \
        --rate-hz 10 -o "$work/nav.csv" 2>/dev/null
    total=$(sed -n 's/^summary: *//p' "$work/cg.out" | awk '{s += $1} END {printf "%.0f", s}')
    monitor=$(callgrind_annotate --inclusive=yes --threshold=100 "$work/cg.out" |
        awk '/constellation_check/ && !n++ {gsub(",", "", $1); print $1}')
    echo "$bin total $total monitor ${monitor:-0}"
    rm -f "$work"/cg.out*
done
