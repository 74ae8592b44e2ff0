#!/usr/bin/env bash
# Whether two builds give the same AHRS output on every shared BROAD trial, real time and
# offline, with the benchmark's configuration: compares the first 19 columns of the AHRS CSV
# (the columns both have; a build with the online hard-iron columns appends 7) byte for byte.
#   bash bench/broad/same_as.sh OLD_BIN NEW_BIN [EXTRA AHRS ARGUMENTS]
# Prints one line per trial and mode and exits 1 if any differs.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
old="$1"
new="$2"
shift 2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
for trial in "$root"/../shared/data/broad/[0-9]*.csv; do
    for mode in "" "--offline"; do
        for which in old new; do
            bin="$old"
            [ "$which" = new ] && bin="$new"
            "$bin" ahrs "$trial" -o "$work/$which.csv" --frame enu \
                --config "$root/bench/broad/broad.toml" $mode "$@" >/dev/null 2>&1
            cut -d, -f1-19 "$work/$which.csv" >"$work/$which.19"
        done
        name="$(basename "$trial" .csv) ${mode:-real-time}"
        if cmp -s "$work/old.19" "$work/new.19"; then
            echo "$name: same"
        else
            echo "$name: DIFFERENT"
            status=1
        fi
    done
done
exit "$status"
