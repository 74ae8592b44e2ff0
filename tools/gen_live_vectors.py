#!/usr/bin/env python3
"""Reference vectors of `sextant live` pass-through (crates/sextant-cli/tests/live_passthrough.rs).

Writes, under crates/sextant-cli/tests/data/live/:
- walk_head.ubx: the first 8 NAV-PVT frames of the shared walk log
  (../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx), byte for byte;
- walk_head.nmea: the NMEA sentences of its first 8 epochs (RMC, GGA, GLL, TXT), as received;
- rtk.nmea: 4 synthetic epochs built with pynmea2 (GGA before RMC, then VTG, GSA, HDT; RTK
  fixed quality 4, HDOP 0.62, the receiver's geoid separation -21.387 m) from 17:30:01 UTC on
  2024-08-27;
- expected.json: pyubx2's fields of each NAV-PVT and pynmea2's fields of every GGA, RMC, VTG and
  HDT of the NMEA files, as the test compares them.

Run from the repository root: python3 tools/gen_live_vectors.py (pip install pyubx2 pynmea2).
"""
import json
import os
import re

import pynmea2
from pyubx2 import UBXReader

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WALK = os.path.join(ROOT, "..", "shared", "data", "real", "rtklibexplorer-walk_0827", "gnss_1730.ubx")
OUT = os.path.join(ROOT, "crates", "sextant-cli", "tests", "data", "live")
EPOCHS = 8


def nav_pvt_frames(data):
    frames = []
    with open(WALK, "rb") as f:
        for raw, msg in UBXReader(f, protfilter=2, quitonerror=0):
            if msg.identity == "NAV-PVT":
                frames.append((raw, msg))
            if len(frames) == EPOCHS:
                break
    return frames


def pvt_fields(m):
    return {
        "year": m.year, "month": m.month, "day": m.day, "hour": m.hour, "min": m.min,
        "second": m.second, "nano": m.nano, "fixType": m.fixType, "carrSoln": m.carrSoln,
        "diffSoln": m.diffSoln, "numSV": m.numSV, "lat": m.lat, "lon": m.lon,
        "height_mm": m.height, "hMSL_mm": m.hMSL, "gSpeed_mm_s": m.gSpeed,
        "headMot_deg": float(m.headMot),
    }


def num(x):
    return None if x in (None, "") else float(x)


def nmea_fields(line):
    m = pynmea2.parse(line)
    d = {"type": m.sentence_type}
    if m.sentence_type == "GGA":
        d.update(time=str(m.timestamp), quality=m.gps_qual, num_sats=int(m.num_sats),
                 hdop=float(m.horizontal_dil), alt_msl_m=float(m.altitude),
                 geoid_sep_m=float(m.geo_sep), lat_deg=m.latitude, lon_deg=m.longitude)
    elif m.sentence_type == "RMC":
        d.update(time=str(m.timestamp), date=str(m.datestamp), status=m.status,
                 speed_kn=num(m.spd_over_grnd), course_deg=num(m.true_course))
    elif m.sentence_type == "VTG":
        d.update(course_deg=num(m.true_track), speed_kn=num(m.spd_over_grnd_kts))
    elif m.sentence_type == "HDT":
        d.update(heading_deg=num(m.heading))
    return d


def rtk_epochs():
    lines = []
    for k in range(4):
        t = "1730%02d.00" % (1 + k)
        lat, lon = "4005.80149%02d" % (50 + k), "10508.82998%02d" % (90 - k)
        lines.append(str(pynmea2.GGA("GN", "GGA", (t, lat, "N", lon, "W", "4", "12", "0.62",
                                                   "1601.435", "M", "-21.387", "M", "1.0", "0000"))))
        lines.append(str(pynmea2.RMC("GN", "RMC", (t, "A", lat, "N", lon, "W", "2.345", "87.65",
                                                   "270824", "", "", "R"))))
        lines.append(str(pynmea2.VTG("GN", "VTG", ("87.65", "T", "", "M", "2.345", "N", "4.343", "K", "R"))))
        lines.append(str(pynmea2.GSA("GN", "GSA", ("A", "3", "02", "05", "12", "", "", "", "", "", "", "", "", "",
                                                   "1.10", "0.62", "0.91"))))
        lines.append(str(pynmea2.HDT("GN", "HDT", ("%.2f" % (88.0 + k), "T"))))
    return lines


def main():
    os.makedirs(OUT, exist_ok=True)
    data = open(WALK, "rb").read()
    frames = nav_pvt_frames(data)
    with open(os.path.join(OUT, "walk_head.ubx"), "wb") as f:
        f.write(b"".join(raw for raw, _ in frames))
    sentences = [m.group(0).decode() for m in re.finditer(rb"\$[A-Z]{5},[^\r\n*$]*\*[0-9A-F]{2}", data)]
    # The first EPOCHS epochs: up to the (EPOCHS + 1)-th RMC.
    rmc = [i for i, s in enumerate(sentences) if s.startswith("$GNRMC")]
    head = sentences[: rmc[EPOCHS]]
    with open(os.path.join(OUT, "walk_head.nmea"), "w", newline="") as f:
        f.write("".join(s + "\r\n" for s in head))
    rtk = rtk_epochs()
    with open(os.path.join(OUT, "rtk.nmea"), "w", newline="") as f:
        f.write("".join(s + "\r\n" for s in rtk))
    keep = ("GGA", "RMC", "VTG", "HDT")
    expected = {
        "walk_head.ubx": [pvt_fields(m) for _, m in frames],
        "walk_head.nmea": [nmea_fields(s) for s in head if s[3:6] in keep],
        "rtk.nmea": [nmea_fields(s) for s in rtk if s[3:6] in keep],
    }
    with open(os.path.join(OUT, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
