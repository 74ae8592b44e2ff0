#!/usr/bin/env bash
# Instructions executed (valgrind's callgrind, all threads) by a forward `ins` run on
# dev_city_outage, for each binary given: a count that does not drift with the machine's load,
# to compare two builds (say main's and a branch's) side by side. Run from the repository root:
#
#   bash bench/gnss-ins/callgrind.sh BIN [BIN…]
#
# Prints one line per binary: its path and the total instruction count (Ir).
set -euo pipefail
cd "$(dirname "$0")/../.."
data=../shared/data/gnss-ins-sim/dev_city_outage
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for bin in "$@"; do
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
        "$bin" ins --gnss-ins-sim "$data" -o "$work/nav.csv" --quiet >/dev/null 2>"$work/log"
    ir=$(sed -n 's/^summary: *//p' "$work/cg.out")
    printf '%s\t%s instructions\n' "$bin" "$ir"
done
