#!/usr/bin/env bash
# Instruction counts of the AHRS on one BROAD trial, for comparing two builds on a loaded
# machine (callgrind counts do not depend on the load):
#   bash bench/broad/callgrind.sh BIN [BIN ...] [-- EXTRA AHRS ARGUMENTS]
# prints, per binary, the instructions executed inside the per-sample update (real time) and
# inside `offline::smooth` (--offline) on trial 32 with the benchmark's configuration, and
# those of the whole run. The update is `Ahrs::update_aided` in builds before the filter was
# generic over its error-state size and `Filter<_>::update_aided` behind the public `Ahrs`
# since; callgrind collects only while inside it (--toggle-collect), so the count is the
# function's inclusive cost whatever was inlined into it. Arguments after `--` go to every
# run (e.g. `-- --no-mag`); CONFIG=FILE replaces the configuration (e.g.
# CONFIG=bench/broad/hard_iron.toml for online hard iron).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
trial="$root/../shared/data/broad/32_disturbed_attached_magnet_1cm.csv"
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Instructions of a callgrind output file (its totals line).
total() { callgrind_annotate "$1" 2>/dev/null | awk '/PROGRAM TOTALS/ { n = $1; gsub(",", "", n); print n; exit }'; }
for bin in "${bins[@]}"; do
    for mode in "" "--offline"; do
        if [ -n "$mode" ]; then
            toggles=(--toggle-collect='sextant::fusion::ahrs::offline::smooth')
            what="offline::smooth"
        else
            toggles=(--toggle-collect='sextant::fusion::ahrs::filter::Ahrs::update_aided'
                --toggle-collect='sextant::fusion::ahrs::filter::Filter<*>::update_aided')
            what="update_aided"
        fi
        run=("$bin" ahrs "$trial" -o "$work/att.csv" --frame enu
            --config "${CONFIG:-$root/bench/broad/broad.toml}" $mode "$@")
        valgrind --tool=callgrind --callgrind-out-file="$work/inside.out" "${toggles[@]}" \
            "${run[@]}" >/dev/null 2>"$work/err.txt" || { cat "$work/err.txt" >&2; exit 1; }
        valgrind --tool=callgrind --callgrind-out-file="$work/whole.out" "${run[@]}" \
            >/dev/null 2>"$work/err.txt" || { cat "$work/err.txt" >&2; exit 1; }
        echo "$bin ${mode:-real-time}: $what $(total "$work/inside.out") instructions" \
            "(whole run $(total "$work/whole.out"))"
    done
done
