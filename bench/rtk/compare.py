"""Runs `sextant rtk` and RTKLIB's rnx2rtkp on the GSI 0759/3040 pair and prints a Markdown
table: fixed epochs, horizontal/vertical RMS of the fixed epochs against the reference position
(../shared/data/gnss/README.md), median wall time of repeated runs and the time ratio, and with
callgrind the instruction counts; needs numpy (bench/spp/compare.py). usage: compare.py SEXTANT RNX2RTKP CALLGRIND(0|1)"""

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "spp"))
from compare import enu_rotation  # noqa: E402  (bench/spp: WGS84 ECEF -> ENU rotation)

DATA = os.environ.get("GNSS_DATA", "../shared/data/gnss/gsi-0759-3040-2005")
REF = (-3976219.1880, 3382371.6059, 3652511.1427)
BASE = (-3978241.958, 3382840.234, 3649900.853)
REPEAT = 21


C = enu_rotation(REF).tolist()


def rms(points):
    h2 = v2 = 0.0
    for p in points:
        d = [p[i] - REF[i] for i in range(3)]
        e, n, u = (sum(C[r][k] * d[k] for k in range(3)) for r in range(3))
        h2 += e * e + n * n
        v2 += u * u
    n = max(len(points), 1)
    return math.sqrt(h2 / n) * 1e3, math.sqrt(v2 / n) * 1e3


def read_pos(path):
    """(epochs, fixed positions) of an ECEF .pos file."""
    epochs, fixed = 0, []
    for line in open(path):
        if line.startswith("%") or not line.strip():
            continue
        f = line.split()
        epochs += 1
        if f[5] == "1":
            fixed.append(tuple(float(v) for v in f[2:5]))
    return epochs, fixed


def timed(cmd):
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def instructions(cmd, out):
    log = os.path.join(out, "cg.log")
    subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}/cg.out", f"--log-file={log}"] + cmd,
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for line in open(log):
        if "Collected" in line:
            return int(line.split()[-1])
    return 0


def main():
    sextant, rnx, callgrind = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
    rover, base, nav = (os.path.join(DATA, f) for f in ("07590920.05o", "30400920.05o", "30400920.05n"))
    base_pos = ",".join(str(v) for v in BASE)
    out = tempfile.mkdtemp()
    print(f"# bench/rtk results ({time.strftime('%Y-%m-%d', time.gmtime())}, load {os.getloadavg()[0]:.1f})")
    print()
    print("GSI 0759 (rover) / 3040 (base), 120 epochs, GPS L1+L2, 15° mask. RMS of the fixed epochs")
    print(f"against the reference position, mm; wall time: median of {REPEAT} runs, whole process.")
    print()
    print("| mode | program | fixed / epochs out | H RMS | V RMS | time (s) | time / RTKLIB | instructions |")
    print("|---|---|---|---|---|---|---|---|")
    for mode, p in (("kinematic", "2"), ("static", "3")):
        ours_pos = os.path.join(out, f"{mode}.pos")
        ours = [sextant, "rtk", "--rover", rover, "--base", base, f"--base-pos={base_pos}", "--nav", nav,
                "--mode", mode, "-o", os.path.join(out, f"{mode}.csv"), "--pos-out", ours_pos, "--quiet"]
        theirs_pos = os.path.join(out, f"rtklib_{mode}.pos")
        theirs = [rnx, "-p", p, "-m", "15", "-e", "-t", "-r", *(str(v) for v in BASE), rover, base, nav,
                  "-o", theirs_pos]
        rows = []
        for name, cmd, pos in (("RTKLIB 2.4.3", theirs, theirs_pos), ("sextant", ours, ours_pos)):
            for f in (pos, pos.replace(".pos", ".csv")):
                if os.path.exists(f):
                    os.remove(f)
            t = timed(cmd)
            n, fixed = read_pos(pos)
            h, v = rms(fixed)
            ins = instructions(cmd, out) if callgrind else 0
            rows.append((name, len(fixed), n, h, v, t, ins))
        t_ref = rows[0][5]
        for name, nf, n, h, v, t, ins in rows:
            ins_text = f"{ins:,}" if ins else "–"
            print(f"| {mode} | {name} | {nf} / {n} | {h:.2f} | {v:.2f} | {t:.4f} | {t / t_ref:.2f} | {ins_text} |")


main()
