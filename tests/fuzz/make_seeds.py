#!/usr/bin/env python3
"""Writes the generated seed inputs of the fuzz targets that take binary input.

usage: make_seeds.py ubx_decoder|wire_samples OUT_DIR

ubx_decoder: well-formed UBX frames (NAV-PVT, RXM-RAWX with GPS and GLONASS measurements,
RXM-SFRBX words, an unknown message, a frame with a bad checksum, a cut frame), alone and
concatenated, so the fuzzer starts past the checksum. wire_samples: one input per sample type
(the first byte picks it), the rest pseudo-random with a fixed seed.
"""
import os
import random
import struct
import sys


def ubx(cls, msg_id, payload):
    body = bytes([cls, msg_id]) + struct.pack("<H", len(payload)) + payload
    a = b = 0
    for x in body:
        a = (a + x) & 0xFF
        b = (b + a) & 0xFF
    return b"\xb5\x62" + body + bytes([a, b])


def nav_pvt(itow_ms):
    p = struct.pack("<IHBBBBBBIiBBBBiiiiIIiiiiiIIH", itow_ms, 2021, 8, 27, 3, 15, 42, 0x37, 20, 0,
                    3, 0x01, 0, 14, 1141694000, 223376000, 60000, 58000, 1500, 2500, 100, -50, 3,
                    112, 4500000, 400, 50000, 120)
    return ubx(0x01, 0x07, p + bytes(92 - len(p)))


def rawx(tow_s, week, sats):
    head = struct.pack("<dHbBBB2x", tow_s, week, 18, len(sats), 0x01, 1)
    meas = b""
    for gnss, sv, pr, cno in sats:
        meas += struct.pack("<ddfBBBBHBBBBB x", pr, pr / 0.19, -1200.5, gnss, sv, 0, 7 if gnss == 6 else 0,
                            64000, cno, 3, 2, 4, 0x0F)
    return ubx(0x02, 0x15, head + meas)


def sfrbx(gnss, sv, words):
    head = struct.pack("<BBBBBBBB", gnss, sv, 0, 0, len(words), 0, 2, 0)
    return ubx(0x02, 0x13, head + b"".join(struct.pack("<I", w) for w in words))


def ubx_seeds():
    rnd = random.Random(827)
    sats = [(0, 5, 21234567.25, 42), (0, 13, 23456789.5, 35), (6, 3, 19876543.0, 30), (6, 17, 22001234.75, 28)]
    frames = {
        "nav_pvt": nav_pvt(357360000),
        "rawx": rawx(357360.0, 2172, sats),
        "rawx_empty": rawx(357361.0, 2172, []),
        "sfrbx_gps": sfrbx(0, 5, [0x22C000E4 ^ (i << 6) for i in range(10)]),
        "sfrbx_glonass": sfrbx(6, 3, [rnd.getrandbits(32) for _ in range(4)]),
        "unknown": ubx(0x0A, 0x04, b"canyon"),
    }
    bad = bytearray(frames["nav_pvt"])
    bad[-1] ^= 0xFF
    frames["bad_checksum"] = bytes(bad)
    frames["cut"] = frames["rawx"][:40]
    frames["stream"] = b"".join([frames["nav_pvt"], b"\x00\xb5", frames["rawx"], frames["sfrbx_gps"],
                                 frames["rawx_empty"], frames["cut"]])
    return frames


def wire_seeds():
    rnd = random.Random(71)
    names = ["imu", "pseudoranges", "fix", "estimate", "final_state", "residuals", "status", "odometry"]
    return {n: bytes([k]) + bytes(rnd.getrandbits(8) for _ in range(600)) for k, n in enumerate(names)}


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("ubx_decoder", "wire_samples"):
        sys.exit(__doc__)
    seeds = ubx_seeds() if sys.argv[1] == "ubx_decoder" else wire_seeds()
    os.makedirs(sys.argv[2], exist_ok=True)
    for name, data in seeds.items():
        with open(os.path.join(sys.argv[2], name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
