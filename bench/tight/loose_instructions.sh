#!/usr/bin/env bash
# Instruction counts (valgrind --tool=callgrind, which do not drift with the machine's load) of
# a loosely coupled run, for two builds: the tight-coupling change must add no per-sample work
# to the loose path. The run is bench/gnss-ins's dev_climb_turns command (73 200 IMU samples,
# gnss-ins-sim data from ../shared).
#
# Usage: bench/tight/loose_instructions.sh OLD_SEXTANT NEW_SEXTANT   (from the repository root)
set -euo pipefail
data=../shared/data/gnss-ins-sim/dev_climb_turns
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for bin in "$@"; do
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" ins --gnss-ins-sim "$data" \
        -o "$work/nav.csv" --config bench/gnss-ins/gnss-ins-sim.toml --quiet 2> "$work/vg.txt"
    total=$(grep -E '^summary:|^totals:' "$work/cg.out" | head -1 | awk '{print $2}')
    samples=$(($(wc -l < "$work/nav.csv") - 1))
    echo "$bin: $total instructions, $samples rows, $((total / samples)) per IMU sample"
    sha256sum "$work/nav.csv" | cut -c1-16
done
