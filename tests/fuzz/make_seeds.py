#!/usr/bin/env python3
"""Writes the generated seed inputs of the fuzz targets that take binary input.

usage: make_seeds.py ubx_decoder|wire_samples|journal_rows|rinex_reader OUT_DIR

ubx_decoder: well-formed UBX frames (NAV-PVT, RXM-RAWX with GPS and GLONASS measurements,
RXM-SFRBX words, an unknown message, a frame with a bad checksum, a cut frame), alone and
concatenated, so the fuzzer starts past the checksum. wire_samples: one input per sample type
(the first byte picks it), the rest pseudo-random with a fixed seed. journal_rows: one row of each
kind the server journals (kind byte, then the payload it writes). rinex_reader: a RINEX 3.04
navigation file (GPS, Galileo, BeiDou and GLONASS records), a NUL, and an observation file, whole
and with the breaks the readers report (cut record, wrong version, bad number, miscounted epoch).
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


def journal_seeds():
    """Journal rows: a kind byte (server/journal.cpp's numbering) and the payload the server writes."""
    sat = ("SAT G03 22494626.190825794 -608616.139938075 25653588.54073633 -6851324.3586046 -409.45105740123995 "
           "-814.110189054709 -3011.9212308004485 -203730.59353625786 8.746492941866913 4.205298624819105 "
           "35.27593632407912 213.03386439824962 40.713141528988665 -2509.1873853184657\n")
    rows = {
        "imu": (0, "IMU 1330840800000000000 0.269 0.219 9.79 0.0022 0.0057 -0.0039 0.8546 0.0175 -0.0032 0.5189\n"),
        "imu_raw": (0, "IMU 1330840800010000000 0.285 0.213 9.803 0.0061 -0.0028 -0.0056\n"),
        "pseudoranges": (1, "GNSS 1330840800000000000 4\n" + sat + sat.replace("G03", "G07") +
                         sat.replace("G03", "E11") + sat.replace("G03", "C20")),
        "fix": (2, "FIX 1330840800000000000 -2417383.3650498935 5386431.275491286 2405189.5705666407 1.0597 10 "
                   "5.9465 -6.9494 -0.2548 14.4356 1.5606 4.4004\n"),
        "window": (3, "set-window fgo-tc 7.25"),
        "batch": (3, "set-window all inf"),
        "reset": (3, "reset all 0"),
        "published": (4, ""),
        "published_counters": (4, "imu 3 0 3 epochs 1 0 0 fixes 0 0 0 odometry 0 2 0"),
        "odometry": (5, "ODOM 1330840800005000000 8.25 0.0125 0.01 0.0004\n"),
    }
    return {name: bytes([kind]) + text.encode() for name, (kind, text) in rows.items()}



def rinex_line(content, label):
    return f"{content:<60}{label:<20}\n"


def rinex_seeds():
    nav = (rinex_line("     3.04           N: GNSS NAV DATA    M: Mixed", "RINEX VERSION / TYPE")
           + rinex_line("GPSA   1.1176E-08  7.4506E-09 -5.9605E-08 -5.9605E-08", "IONOSPHERIC CORR")
           + rinex_line("GPSB   9.0112E+04  1.6384E+04 -1.9661E+05 -6.5536E+04", "IONOSPHERIC CORR")
           + rinex_line("", "END OF HEADER"))
    orbit = [(83, -16.78, 4.7e-9, 2.73), (-8.9e-7, 8.6e-3, 5.6e-6, 5153.64), (410400, 1.1e-8, 2.24, -1.6e-7),
             (0.9657, 271.7, -2.06, -7.96e-9), (9.7e-11, 1, 2381, 0), (2, 0, 9.3e-9, 83), (408756, 4, 0, 0)]

    def record(sat):
        text = f"{sat} 2025 08 28 18 00 00{-3.4e-4:19.12E}{1.3e-11:19.12E}{0.0:19.12E}\n"
        return text + "".join("    " + "".join(f"{v:19.12E}" for v in line) + "\n" for line in orbit)

    glonass = "R05 2025 08 28 17 45 00" + f"{1e-5:19.12E}" * 3 + "\n" + ("    " + f"{1.0:19.12E}" * 4 + "\n") * 3
    nav_body = nav + record("G10") + record("E07") + record("C21") + glonass
    obs = (rinex_line("     3.04           OBSERVATION DATA    M: Mixed", "RINEX VERSION / TYPE")
           + rinex_line("G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES")
           + rinex_line("E    2 C1C S1C", "SYS / # / OBS TYPES")
           + rinex_line("C    2 C2I C6I", "SYS / # / OBS TYPES")
           + rinex_line("  2025    08    28    17    30   39.7480000     GPS", "TIME OF FIRST OBS")
           + rinex_line("", "END OF HEADER"))
    sats = ("G10  20576396.770   108129693.9341       1064.326          51.000\n"
            "E07  23205808.406          48.000\n"
            "C21  21000000.125  22000000.250\n")

    def epoch(seconds, count, flag=0):
        return f"> 2025 08 28 17 30 {seconds:>10}  {flag}{count:3d}\n"

    obs_body = obs + epoch("39.7480000", 3) + sats + epoch("39.9980000", 3) + sats
    seeds = {
        "whole": nav_body + "\0" + obs_body,
        "cut_record": nav_body[:-120] + "\0" + obs_body[:-40],
        "wrong_version": nav_body.replace("3.04", "2.11", 1) + "\0" + obs_body.replace("3.04", "4.01", 1),
        "bad_number": nav_body.replace("5.153640000000E+03", "5.15364.000000E+03") + "\0"
                      + obs_body.replace("20576396.770", "2057x396.770"),
        "miscounted": nav_body + "\0" + obs + epoch("39.7480000", 5) + sats + epoch("40.0000000", 2, 4) + "x\ny\n"
                      + epoch("39.0000000", 1) + sats,
    }
    return {name: text.encode() for name, text in seeds.items()}



GENERATORS = {"ubx_decoder": ubx_seeds, "wire_samples": wire_seeds, "journal_rows": journal_seeds,
              "rinex_reader": rinex_seeds}


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in GENERATORS:
        sys.exit(__doc__)
    seeds = GENERATORS[sys.argv[1]]()
    os.makedirs(sys.argv[2], exist_ok=True)
    for name, data in seeds.items():
        with open(os.path.join(sys.argv[2], name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
