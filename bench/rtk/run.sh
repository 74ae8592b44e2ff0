#!/usr/bin/env bash
# Benchmarks `sextant rtk` against RTKLIB 2.4.3's rnx2rtkp on the shared GSI 0759 (rover) /
# 3040 (base) data, both built and run here in the same run: fixed epochs, horizontal and
# vertical RMS against the reference position of the data README, and run times (median of
# repeated runs) with their ratio; with --callgrind also instruction counts (machine loaded).
# usage: bench/rtk/run.sh [--callgrind] [path/to/sextant]   (default target/release/sextant)
# RTKLIB_SRC: an RTKLIB 2.4.3 source tree (default: cloned, branch rtklib_2.4.3, into
# target/rtklib-2.4.3); it is built outside the repository's sources, in target/.
# Writes bench/rtk/results.md; needs gcc, git and python3 (standard library only).
set -euo pipefail
cd "$(dirname "$0")/../.."
CALLGRIND=0
if [ "${1:-}" = "--callgrind" ]; then CALLGRIND=1; shift; fi
BIN=${1:-target/release/sextant}
[ -x "$BIN" ] || cargo build --release -p sextant-cli
SRC=${RTKLIB_SRC:-target/rtklib-2.4.3}
if [ ! -f "$SRC/src/rtklib.h" ]; then
  git clone --quiet --depth 1 --branch rtklib_2.4.3 https://github.com/tomojitakasu/RTKLIB "$SRC"
fi
RNX=target/rtklib-bin/rnx2rtkp
if [ ! -x "$RNX" ]; then
  mkdir -p target/rtklib-bin
  # The options of the project makefile (app/consapp/rnx2rtkp/gcc) without TRACE and IERS.
  gcc -O3 -w -DENAGLO -DENAQZS -DENAGAL -DENACMP -DENAIRN -DNFREQ=3 -I"$SRC/src" \
    "$SRC/app/consapp/rnx2rtkp/rnx2rtkp.c" "$SRC"/src/*.c "$SRC"/src/rcv/*.c \
    -o "$RNX" -lm -lpthread
fi
python3 bench/rtk/compare.py "$BIN" "$RNX" "$CALLGRIND" | tee bench/rtk/results.md
