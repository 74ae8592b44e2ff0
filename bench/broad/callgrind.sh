#!/usr/bin/env bash
# Instruction counts of the AHRS on one BROAD trial, for comparing two builds on a loaded
# machine (callgrind counts do not depend on the load):
#   bash bench/broad/callgrind.sh BIN [BIN ...]
# prints, per binary, the inclusive instructions of `Ahrs::update_aided` (real time) and of
# `smooth` (--offline) on trial 32 with the benchmark's configuration (callgrind_annotate's
# first line for the symbol: the part attributed to the function's own source file).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
trial="$root/../shared/data/broad/32_disturbed_attached_magnet_1cm.csv"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for bin in "$@"; do
    for mode in "" "--offline"; do
        out="$work/cg.out"
        valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" ahrs "$trial" \
            -o "$work/att.csv" --frame enu --config "$root/bench/broad/broad.toml" $mode \
            >/dev/null 2>&1
        if [ -n "$mode" ]; then symbol="ahrs::offline::smooth"; else symbol="Ahrs::update_aided"; fi
        callgrind_annotate --inclusive=yes "$out" >"$work/annotated.txt"
        count="$(grep -m1 "$symbol" "$work/annotated.txt" | awk '{print $1}')"
        echo "$bin ${mode:-real-time}: $symbol $count instructions"
    done
done
