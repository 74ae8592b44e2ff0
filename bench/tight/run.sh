#!/usr/bin/env bash
# Tightly vs loosely coupled GNSS/INS on the same raw GNSS (docs/gnss_ins.md, "Tight
# coupling"): `sextant simulate examples/scenarios/gnss_raw.toml` with 20 seeds, then
#   * urban canyon: from 100 to 130 s only the 3 satellites highest at 100 s are kept in
#     gnss_raw.csv, from 130 to 160 s only the 2 highest (bench/tight/canyon.py cut);
#   * full sky: the file as simulated.
# Each data set runs through `sextant ins --profile car --gnss-raw … --nav …` twice, with
# `--coupling loose` (single-point fixes from the same epochs: none with fewer than four
# satellites) and `--coupling tight`; the score is the horizontal RMS error against truth.csv
# over the canyon window (100–160 s) and over the navigation (40–169 s) for the full sky.
# Prints one row per seed and the pooled RMS with the tight/loose ratio.
#
# Usage: bench/tight/run.sh [SEXTANT] [RUNS]   (from the repository root; default
# target/release/sextant, 20 runs). Needs python3 (standard library only).
set -euo pipefail
sextant=${1:-target/release/sextant}
runs=${2:-20}
here=$(cd "$(dirname "$0")" && pwd)
nav=examples/scenarios/data/07590920.05n
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$sextant" simulate examples/scenarios/gnss_raw.toml -o "$work/sim" --runs "$runs" --seed 1 --quiet
printf '%-8s %12s %12s %12s %12s\n' run canyon_loose canyon_tight sky_loose sky_tight
dirs=("$work"/sim/run_*)
[ -d "${dirs[0]}" ] || dirs=("$work/sim")
for dir in "${dirs[@]}"; do
    run=$(basename "$dir")
    python3 "$here/canyon.py" cut "$dir/gnss_raw.csv" "$dir/canyon.csv" 100 160 130
    row=()
    for data in canyon gnss_raw; do
        if [ "$data" = canyon ]; then window=(100 160); else window=(40 169); fi
        for coupling in loose tight; do
            "$sextant" ins --profile car --imu "$dir/imu.csv" --gnss-raw "$dir/$data.csv" \
                --nav "$nav" --coupling "$coupling" --rate-hz 10 --quiet \
                -o "$dir/nav_${data}_$coupling.csv"
            row+=("$(python3 "$here/canyon.py" score "$dir/nav_${data}_$coupling.csv" \
                "$dir/truth.csv" "${window[@]}" | cut -d' ' -f1)")
        done
    done
    printf '%-8s %12s %12s %12s %12s\n' "$run" "${row[@]}"
done | tee "$work/table.txt"
python3 "$here/canyon.py" summary "$work/table.txt"
