#!/usr/bin/env bash
# Instructions executed (valgrind's callgrind) by a forward `ins` run on dev_city_outage, for
# each binary given: a count that does not drift with the machine's load, to compare two builds
# (say main's and a branch's) side by side. Run from the repository root:
#
#   bash bench/gnss-ins/callgrind.sh [--kf-gins | --ahrs] BIN [BIN…]
#
# Without an option the run reads the gnss-ins-sim folder; with --kf-gins, KF-GINS's own files
# (imu.txt, gnss.txt, kf-gins.yaml copied to a scratch folder), the command of
# kf_gins_speed.py: `ins --kf-gins kf-gins.yaml --kf-gins-initial-state -o nav.csv`; with
# --ahrs, `sextant ahrs` on the first BROAD trial (the check that the shared CSV writer does
# not slow the AHRS output).
# With --kf-gins, a binary named KF-GINS is run as KF-GINS itself (`KF-GINS kf-gins.yaml`, in
# the same scratch folder), so that the peer's count sits beside ours.
# Prints one line per binary: its path, the total instruction count (Ir) and the count of each
# thread (main: setup and the filter; then, by start order, the IMU reader and the CSV writer
# and any other), since on two cores the wall time follows both the total and the largest.
# Where a thread's instructions go: `callgrind_annotate --inclusive=yes FILE` on the per-thread
# files, which are kept with --keep DIR (given before the binaries).
set -euo pipefail
cd "$(dirname "$0")/../.."
data=../shared/data/gnss-ins-sim/dev_city_outage
mode=sim
case "${1:-}" in
    --kf-gins) mode=kf-gins; shift ;;
    --ahrs) mode=ahrs; shift ;;
esac
keep=""
if [[ ${1:-} == --keep ]]; then
    keep=$(realpath "$2")
    mkdir -p "$keep"
    shift 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [[ $mode == kf-gins ]]; then
    cp "$data"/kf-gins/{imu.txt,gnss.txt,kf-gins.yaml} "$work/"
fi
for bin in "$@"; do
    bin=$(realpath "$bin")
    rm -f "$work"/cg.out*
    if [[ $mode == kf-gins && $(basename "$bin") == KF-GINS ]]; then
        (cd "$work" && valgrind --tool=callgrind --separate-threads=yes \
            --callgrind-out-file="$work/cg.out" "$bin" kf-gins.yaml >/dev/null 2>"$work/log")
    elif [[ $mode == kf-gins ]]; then
        (cd "$work" && valgrind --tool=callgrind --separate-threads=yes \
            --callgrind-out-file="$work/cg.out" "$bin" ins --kf-gins kf-gins.yaml \
            --kf-gins-initial-state -o nav.csv --quiet >/dev/null 2>"$work/log")
    elif [[ $mode == ahrs ]]; then
        valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$work/cg.out" \
            "$bin" ahrs ../shared/data/broad/01_undisturbed_slow_rotation_A.csv \
            -o "$work/att.csv" --frame enu >/dev/null 2>"$work/log"
    else
        valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$work/cg.out" \
            "$bin" ins --gnss-ins-sim "$data" -o "$work/nav.csv" --quiet >/dev/null 2>"$work/log"
    fi
    total=0
    threads=""
    for f in "$work"/cg.out-*; do
        ir=$(sed -n 's/^summary: *//p' "$f")
        total=$((total + ir))
        # Threads that only wait (signal handling) are left out of the list.
        if ((ir > 1000000)); then
            threads="$threads $ir"
        fi
    done
    printf '%s\t%s instructions\tthreads:%s\n' "$bin" "$total" "$threads"
    if [[ -n $keep ]]; then
        n=$(find "$keep" -maxdepth 1 -name 'run*' | wc -l)
        mkdir -p "$keep/run$n"
        cp "$work"/cg.out-* "$keep/run$n/"
        echo "$bin" >"$keep/run$n/binary"
    fi
done
