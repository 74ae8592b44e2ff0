#!/usr/bin/env python3
"""Reference frames for sextant-io's MON-HW and MON-RF decoders (the receiver's jamming
indicators).

pyubx2 (PyPI, tested with 1.4.0) builds every frame from the u-blox interface description's
field tables (UBXMessage with named fields), including a jammed receiver (jammingState
warning / critical, low AGC count, high noise) and a clean one, then parses them back with
UBXReader. The frames go to `ubx_mon_pyubx2.ubx`, pyubx2's decoded fields to
`ubx_mon_pyubx2.json`, and one frame of each message to the UBX fuzz corpus.

Run from the repository root: python3 tools/gen_ubx_mon_vectors.py
"""
import json
import random

from pyubx2 import UBXMessage, UBXReader

OUT = "crates/sextant-io/tests/data/protocols"
CORPUS = "fuzz/corpus/ubx"


def x(value, n):
    """An X-type (bitfield) attribute: pyubx2 takes these as little-endian bytes."""
    return value.to_bytes(n, "little")


def mon_hw(rng, jamming_state):
    vp = {f"VP_{k:02}": x(rng.randint(0, 255), 1) for k in range(1, 18)}
    return UBXMessage(
        "MON", "MON-HW", 0,
        pinSel=x(rng.getrandbits(32), 4), pinBank=x(rng.getrandbits(32), 4),
        pinDir=x(rng.getrandbits(32), 4), pinVal=x(rng.getrandbits(32), 4),
        noisePerMS=rng.randint(60, 400), agcCnt=rng.randint(0, 8191),
        aStatus=rng.randint(0, 4), aPower=rng.randint(0, 2),
        rtcCalib=rng.randint(0, 1), safeBoot=rng.randint(0, 1), jammingState=jamming_state,
        xtalAbsent=rng.randint(0, 1), usedMask=x(rng.getrandbits(32), 4),
        jamInd=rng.randint(0, 255), pinIrq=x(rng.getrandbits(32), 4),
        pullH=x(rng.getrandbits(32), 4), pullL=x(rng.getrandbits(32), 4), **vp,
    )


def mon_rf(rng, states):
    fields = {"version": 0, "nBlocks": len(states)}
    for k, state in enumerate(states, start=1):
        fields.update({
            f"blockId_{k:02}": k - 1, f"jammingState_{k:02}": state,
            f"antStatus_{k:02}": rng.randint(0, 4), f"antPower_{k:02}": rng.randint(0, 2),
            f"postStatus_{k:02}": rng.getrandbits(32),
            f"noisePerMS_{k:02}": rng.randint(60, 400), f"agcCnt_{k:02}": rng.randint(0, 8191),
            f"jamInd_{k:02}": rng.randint(0, 255), f"ofsI_{k:02}": rng.randint(-128, 127),
            f"magI_{k:02}": rng.randint(0, 255), f"ofsQ_{k:02}": rng.randint(-128, 127),
            f"magQ_{k:02}": rng.randint(0, 255),
        })
    return UBXMessage("MON", "MON-RF", 0, **fields)


def main():
    rng = random.Random(38)
    msgs = [mon_hw(rng, s) for s in (0, 1, 2, 3)]
    msgs += [mon_rf(rng, s) for s in ([1], [1, 1], [2, 3], [0, 1, 3])]
    stream = b"".join(m.serialize() for m in msgs)
    with open(f"{OUT}/ubx_mon_pyubx2.ubx", "wb") as fh:
        fh.write(stream)
    decoded = []
    for m in msgs:
        p = UBXReader.parse(m.serialize(), validate=1)
        d = {"identity": p.identity}
        for k, v in p.__dict__.items():
            if k.startswith("_"):
                continue
            d[k] = int.from_bytes(v, "little") if isinstance(v, bytes) else v
        decoded.append(d)
    with open(f"{OUT}/ubx_mon_pyubx2.json", "w") as fh:
        json.dump(decoded, fh, indent=0)
    with open(f"{CORPUS}/mon_hw", "wb") as fh:
        fh.write(msgs[2].serialize())
    with open(f"{CORPUS}/mon_rf", "wb") as fh:
        fh.write(msgs[6].serialize())


if __name__ == "__main__":
    main()
