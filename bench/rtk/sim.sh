#!/usr/bin/env bash
# Carrier-phase bench on simulated data: 20 seeds of bench/rtk/sim_car_base.toml through
# `sextant simulate` and `sextant rtk` (kinematic against the 5 km base; moving base with the
# 1 m second antenna and --heading-out), scored against the simulated truth by bench/rtk/sim.py.
# usage: bench/rtk/sim.sh [path/to/sextant] [first seed] [seeds]
#        (default target/release/sextant, 1, 20). Writes bench/rtk/sim_results.md; python3 only.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-target/release/sextant}
[ -x "$BIN" ] || cargo build --release -p sextant-cli
OUT=target/bench-rtk-sim
rm -rf "$OUT"
mkdir -p "$OUT"
python3 bench/rtk/sim.py "$BIN" "${2:-1}" "${3:-20}" "$OUT" | tee bench/rtk/sim_results.md
