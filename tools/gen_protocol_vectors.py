#!/usr/bin/env python3
"""Reference protocol streams for sextant-io's UBX and NMEA tests.

UBX: pyubx2 (PyPI, tested with 1.4.0) builds NAV-PVT, NAV-ATT, NAV-SAT, RXM-RAWX and ESF-MEAS
messages, writes them with garbage and one corrupted frame between them to
`ubx_pyubx2.ubx`, then parses the same frames without the garbage and the corrupted one with pyubx2's UBXReader and records what it
decoded in `ubx_pyubx2.json`. It also summarises the real receiver log
`shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx` (message counts, first NAV-PVT and
RXM-RAWX values) in `ubx_real_summary.json`.

NMEA: pynmea2 (PyPI) parses the sentences in `nmea_sentences.txt` (hand-written, checksums
computed here); its decoded values go to `nmea_pynmea2.json`.

Run from the repository root: python3 tools/gen_protocol_vectors.py
"""
import json
import os
import random
import struct

import pynmea2
from pyubx2 import UBXMessage, UBXReader

OUT = "crates/sextant-io/tests/data/protocols"
REAL = "../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx"


def frame(cls, mid, payload):
    body = bytes([cls, mid]) + struct.pack("<H", len(payload)) + payload
    a = b = 0
    for x in body:
        a = (a + x) & 0xFF
        b = (b + a) & 0xFF
    return b"\xb5\x62" + body + bytes([a, b])


def ubx():
    rng = random.Random(10)
    out = bytearray()  # with garbage and a corrupted frame
    clean = bytearray()  # the valid frames only
    for i in range(20):
        pvt = UBXMessage(
            "NAV", "NAV-PVT", 0,
            iTOW=345600000 + 200 * i, year=2024, month=8, day=27, hour=17, min=30,
            second=i % 60, validDate=1, validTime=1, tAcc=rng.randint(0, 100),
            nano=rng.randint(-500000, 500000), fixType=3, gnssFixOk=1, numSV=rng.randint(4, 30),
            lon=round(-88.2 + rng.uniform(-0.01, 0.01), 7), lat=round(40.09 + rng.uniform(-0.01, 0.01), 7),
            height=rng.randint(150000, 250000), hMSL=rng.randint(150000, 250000),
            hAcc=rng.randint(0, 5000), vAcc=rng.randint(0, 5000),
            velN=rng.randint(-3000, 3000), velE=rng.randint(-3000, 3000), velD=rng.randint(-500, 500),
            gSpeed=rng.randint(0, 4000), headMot=round(rng.uniform(0, 359), 5),
            sAcc=rng.randint(0, 500), headAcc=round(rng.uniform(0, 10), 5), pDOP=round(rng.uniform(0.5, 5), 2),
            headVeh=round(rng.uniform(-180, 180), 5), magDec=round(rng.uniform(-5, 5), 2), magAcc=1.5,
        )
        out += pvt.serialize()
        clean += pvt.serialize()
        att = UBXMessage(
            "NAV", "NAV-ATT", 0, iTOW=345600000 + 200 * i, version=0,
            roll=round(rng.uniform(-30, 30), 5), pitch=round(rng.uniform(-30, 30), 5),
            heading=round(rng.uniform(0, 359), 5), accRoll=0.5, accPitch=0.5, accHeading=1.25,
        )
        out += att.serialize()
        clean += att.serialize()
        # NAV-SAT, RXM-RAWX and ESF-MEAS payloads are packed here from the u-blox field tables
        # and decoded by pyubx2 below.
        n = 3
        sat = struct.pack("<IBBxx", 345600000 + 200 * i, 1, n)
        for k in range(n):
            sat += struct.pack("<BBBbhhI", k, 1 + k * 5, rng.randint(20, 50), rng.randint(-90, 90),
                               rng.randint(0, 359), rng.randint(-300, 300), rng.getrandbits(24))
        out += frame(0x01, 0x35, sat)
        clean += frame(0x01, 0x35, sat)
        if i == 7:
            out += b"garbage\x00\xb5\x62\x01\x07\xff"  # garbage and a truncated header
        m = 4
        raw = struct.pack("<dHbBBBxx", 345600.0 + 0.2 * i, 2329, 18, m, 1, 1)
        for k in range(m):
            raw += struct.pack("<ddfBBBBHBBBBBx", rng.uniform(2e7, 2.6e7), rng.uniform(-1e8, 1e8),
                               rng.uniform(-4000, 4000), k % 3, 3 + k, 0, 7, rng.randint(0, 64500),
                               rng.randint(20, 50), rng.randint(0, 15), rng.randint(0, 15),
                               rng.randint(0, 15), rng.randint(0, 15))
        out += frame(0x02, 0x15, raw)
        clean += frame(0x02, 0x15, raw)
        nm = 6
        esf = struct.pack("<IHH", 100000 + 10 * i, nm << 11, 0)
        for dtype in (14, 13, 5, 16, 17, 18):
            v = rng.randint(-(1 << 23), (1 << 23) - 1)
            esf += struct.pack("<I", (dtype << 24) | (v & 0xFFFFFF))
        f = frame(0x10, 0x02, esf)
        if i == 11:
            bad = bytearray(f)
            bad[10] ^= 0x40  # corrupted: checksum no longer matches; pyubx2 must skip it too
            out += bad
        else:
            out += f
            clean += f
    with open(f"{OUT}/ubx_pyubx2.ubx", "wb") as fh:
        fh.write(out)

    # pyubx2 does not resynchronise after a false header inside garbage, so it decodes the
    # clean stream; the test checks that we find exactly these messages in the dirty one.
    with open("/tmp/ubx_clean.ubx", "wb") as fh:
        fh.write(clean)
    decoded = []
    with open("/tmp/ubx_clean.ubx", "rb") as fh:
        rdr = UBXReader(fh, protfilter=2, quitonerror=2, validate=1, parsing=True)
        for raw, msg in rdr:
            if msg is None:
                continue
            d = {"identity": msg.identity}
            for k, v in msg.__dict__.items():
                if k.startswith("_"):
                    continue
                if isinstance(v, (int, float)):
                    d[k] = v
                elif isinstance(v, bytes):
                    d[k] = int.from_bytes(v, "little")
            decoded.append(d)
    with open(f"{OUT}/ubx_pyubx2.json", "w") as fh:
        json.dump(decoded, fh, indent=0)

    counts = {}
    first_pvt = []
    first_raw = None
    with open(REAL, "rb") as fh:
        rdr = UBXReader(fh, protfilter=2, quitonerror=0, validate=1)
        for raw, msg in rdr:
            if msg is None:
                continue
            counts[msg.identity] = counts.get(msg.identity, 0) + 1
            if msg.identity == "NAV-PVT" and len(first_pvt) < 3:
                first_pvt.append({"iTOW": int(round(msg.iTOW if isinstance(msg.iTOW, (int, float)) else 0)),
                                  "lat": msg.lat, "lon": msg.lon, "height": msg.height,
                                  "numSV": msg.numSV, "fixType": msg.fixType})
            if msg.identity == "RXM-RAWX" and first_raw is None:
                first_raw = {"rcvTow": msg.rcvTow, "week": msg.week, "numMeas": msg.numMeas,
                             "prMes_01": msg.prMes_01, "cpMes_01": msg.cpMes_01, "doMes_01": msg.doMes_01,
                             "svId_01": msg.svId_01, "gnssId_01": msg.gnssId_01, "cno_01": msg.cno_01}
    with open(f"{OUT}/ubx_real_summary.json", "w") as fh:
        json.dump({"counts": counts, "first_nav_pvt": first_pvt, "first_rawx": first_raw}, fh, indent=1)


NMEA = [
    "GPGGA,123519.00,4807.0380000,N,01131.0000000,E,1,08,0.9,545.400,M,46.900,M,,",
    "GNGGA,002153.00,3342.6618000,S,07034.8380000,W,4,12,0.7,1021.532,M,-23.124,M,1.0,0031",
    "GPRMC,123519.00,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W,A",
    "GNRMC,235959.99,V,,,,,,,010100,,,N",
    "GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A",
    "GNGSA,A,3,04,05,,09,12,,,24,,,,,2.5,1.3,2.1,1",
    "GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00",
    "GLGSV,3,3,11,70,42,067,42,71,,,35,1",
    "GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031",
    "HEHDT,274.07,T",
    "INTHS,123.45,A",
    "GPZDA,201530.00,04,07,2002,00,00",
]


def nmea():
    lines = []
    decoded = []
    for body in NMEA:
        ck = 0
        for c in body.encode():
            ck ^= c
        line = f"${body}*{ck:02X}"
        lines.append(line)
        try:
            m = pynmea2.parse(line)
        except pynmea2.SentenceTypeError:
            decoded.append({"type": body[2:5], "talker": body[:2], "pynmea2": "unsupported type"})
            continue
        d = {"type": m.sentence_type, "talker": m.talker}
        for name in ("latitude", "longitude"):
            if hasattr(m, name) and getattr(m, "lat", "x") != "":
                d[name] = getattr(m, name)
        for name in ("gps_qual", "num_sats", "horizontal_dil", "altitude", "geo_sep", "spd_over_grnd",
                     "true_course", "true_track", "mag_track", "spd_over_grnd_kts", "spd_over_grnd_kmph",
                     "mode_fix_type", "pdop", "hdop", "vdop", "num_sv_in_view", "rms", "std_dev_latitude",
                     "std_dev_longitude", "std_dev_altitude", "heading", "day", "month", "year", "status",
                     "mag_variation", "mag_var_dir", "msg_num", "num_messages"):
            if hasattr(m, name):
                v = getattr(m, name)
                if v not in (None, ""):
                    d[name] = v if isinstance(v, (int, float)) else str(v)
        if hasattr(m, "timestamp") and m.timestamp:
            t = m.timestamp
            d["seconds_of_day"] = t.hour * 3600 + t.minute * 60 + t.second + t.microsecond * 1e-6
        if hasattr(m, "datestamp") and m.datestamp:
            d["date"] = m.datestamp.isoformat()
        decoded.append(d)
    with open(f"{OUT}/nmea_sentences.txt", "w") as fh:
        fh.write("\r\n".join(lines) + "\r\n")
    with open(f"{OUT}/nmea_pynmea2.json", "w") as fh:
        json.dump(decoded, fh, indent=1)


if __name__ == "__main__":
    ubx()
    nmea()
