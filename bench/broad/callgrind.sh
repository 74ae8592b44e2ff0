#!/usr/bin/env bash
# Instruction counts of the AHRS on one BROAD trial, for comparing two builds on a loaded
# machine (callgrind counts do not depend on the load):
#   bash bench/broad/callgrind.sh BIN [BIN ...] [-- EXTRA AHRS ARGUMENTS]
# prints, per binary, the inclusive instructions of `Ahrs::update_aided` (real time) and of
# `offline::smooth` (--offline) on trial 32 with the benchmark's configuration, and those of
# the whole run. A function's inclusive count is the sum of callgrind_annotate's lines for it
# (one line per source file its inlined code comes from). Arguments after `--` go to every
# run (e.g. `-- --config bench/broad/hard_iron.toml` for online hard iron; the last --config
# wins).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
trial="$root/../shared/data/broad/32_disturbed_attached_magnet_1cm.csv"
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for bin in "${bins[@]}"; do
    for mode in "" "--offline"; do
        out="$work/cg.out"
        valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" ahrs "$trial" \
            -o "$work/att.csv" --frame enu --config "$root/bench/broad/broad.toml" $mode "$@" \
            >/dev/null 2>&1
        # The per-sample update is `Ahrs::update_aided` (before the filter was generic over its
        # error-state size) or `Filter<_>::update_aided` behind the public `Ahrs` (since).
        if [ -n "$mode" ]; then
            symbol='::ahrs::offline::smooth$'
        else
            symbol='::fusion::ahrs::filter::(public::)?(Ahrs|Filter<_>)::update_aided$'
        fi
        callgrind_annotate --inclusive=yes "$out" >"$work/annotated.txt"
        count="$(awk -v s="$symbol" '
            / => / { next }
            { for (i = 1; i <= NF; i++) if ($i ~ /^[^ ]*:/ && $i ~ s) { n = $1; gsub(",", "", n); sum += n } }
            END { printf "%d", sum }' "$work/annotated.txt")"
        total="$(awk '/PROGRAM TOTALS/ { n = $1; gsub(",", "", n); print n; exit }' "$work/annotated.txt")"
        echo "$bin ${mode:-real-time}: $symbol $count instructions (whole run $total)"
    done
done
