#!/usr/bin/env python3
"""Compares what canyon-fastdds-peer received over Fast DDS with canyon-offline's recording of the
same log (docs/recording-format.md). Numbers are compared as doubles, exactly, except the LC
position residual: the wire carries it in ENU and the recording in ECEF, so their norms are
compared (relative 1e-9, the rotation's rounding).

  compare_with_offline.py PEER_DIR OFFLINE_RECORDING

Checks: every real-time estimate of the recording arrived once, with the same position, velocity,
geodetic position, clock biases, position covariance and attitude; every residual of the
recording arrived with the same value and sigma; every smoothed window's newest state is the
real-time estimate the server published for that epoch; the last window of each factor graph
holds the recording's final states of its epochs. Exit 0 when all hold, 1 otherwise.
"""
import csv
import math
import sys


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def same(a, b):
    return float(a) == float(b)


class Findings:
    def __init__(self):
        self.problems = []

    def check(self, ok, what):
        if not ok and len(self.problems) < 20:
            self.problems.append(what)
        return ok


def compare_estimates(peer, offline, f):
    got = {}
    for r in peer:
        key = (r["estimator"], int(r["time_ns"]))
        f.check(key not in got, f"estimate {key} arrived twice")
        got[key] = r
    want = [r for r in offline if r["kind"] == "realtime"]
    f.check(len(got) == len(want), f"{len(got)} estimates over Fast DDS, {len(want)} real-time rows offline")
    # The recording has the upper triangle of the covariance; the peer's table all nine cells.
    cov = ["cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz"]
    clocks = ["clock_gps_m", "clock_glonass_m", "clock_galileo_m", "clock_beidou_m"]
    compared = 0
    for ref in want:
        key = (ref["estimator"], int(ref["time_ns"]))
        row = got.get(key)
        if not f.check(row is not None, f"estimate {key} did not arrive"):
            continue
        columns = ["x", "y", "z", "vx", "vy", "vz", "latitude_deg", "longitude_deg", "height_m"]
        columns += [c for c in cov + clocks if ref[c] != ""]
        for c in columns:
            f.check(same(row[c], ref[c]), f"estimate {key} {c}: {row[c]} != {ref[c]}")
        for i, c in enumerate(clocks):
            estimated = (int(row["clock_mask"]) >> i) & 1 == 1
            f.check(estimated == (ref[c] != ""), f"estimate {key} {c}: estimated over DDS {estimated}")
        has_attitude = row["has_attitude"] == "1"
        f.check(has_attitude == (ref["qw"] != ""), f"estimate {key}: attitude over DDS {has_attitude}")
        if has_attitude:
            for c in ("qw", "qx", "qy", "qz"):
                f.check(same(row[c], ref[c]), f"estimate {key} {c}: {row[c]} != {ref[c]}")
        compared += 1
    return got, compared


def compare_residuals(peer, offline, f):
    tc = {(r["estimator"], int(r["time_ns"]), r["system"], int(r["prn"])): r for r in peer if r["system"] != "L"}
    lc = {}
    for r in peer:
        if r["system"] == "L":
            lc.setdefault((r["estimator"], int(r["time_ns"])), []).append(float(r["residual_m"]))
    offline_lc = {}
    compared = 0
    for ref in offline:
        key = (ref["estimator"], int(ref["time_ns"]))
        if ref["system"] == "L":
            offline_lc.setdefault(key, []).append(float(ref["residual_m"]))
            continue
        row = tc.get(key + (ref["system"], int(ref["prn"])))
        if not f.check(row is not None, f"residual {key} {ref['system']}{ref['prn']} did not arrive"):
            continue
        f.check(same(row["residual_m"], ref["residual_m"]), f"residual {key}: {row['residual_m']} != {ref['residual_m']}")
        f.check(same(row["sigma_m"], ref["sigma_m"]), f"residual sigma {key}: {row['sigma_m']} != {ref['sigma_m']}")
        compared += 1
    f.check(len(tc) == compared, f"{len(tc)} satellite residuals over Fast DDS, {compared} offline")
    for key, ecef in offline_lc.items():
        enu = lc.get(key)
        if not f.check(enu is not None and len(enu) == 3, f"LC residual {key} did not arrive"):
            continue
        a, b = math.hypot(*enu), math.hypot(*ecef)
        f.check(abs(a - b) <= 1e-9 * max(1.0, b), f"LC residual norm {key}: {a} (ENU) != {b} (ECEF)")
        compared += 1
    f.check(len(lc) == len(offline_lc), f"{len(lc)} LC residual samples over Fast DDS, {len(offline_lc)} offline")
    return compared


def compare_windows(newest, last, estimates, offline, f):
    for w in newest:
        key = (w["estimator"], int(w["time_ns"]))
        e = estimates.get(key)
        if f.check(e is not None, f"window {w['window_seq']} of {key}: no estimate of that epoch"):
            for c in ("x", "y", "z"):
                f.check(same(w[c], e[c]), f"window {key} newest {c}: {w[c]} != estimate's {e[c]}")
    final = {(r["estimator"], int(r["time_ns"])): r for r in offline if r["kind"] == "final"}
    compared = 0
    for s in last:
        key = (s["estimator"], int(s["state_time_ns"]))
        ref = final.get(key)
        if not f.check(ref is not None, f"last window state {key}: no final row offline"):
            continue
        for c in ("x", "y", "z", "vx", "vy", "vz"):
            f.check(same(s[c], ref[c]), f"last window state {key} {c}: {s[c]} != final {ref[c]}")
        compared += 1
    estimators = {s["estimator"] for s in last}
    f.check(estimators == {"fgo-lc", "fgo-tc"}, f"last windows of {sorted(estimators)}, want fgo-lc and fgo-tc")
    return compared


def main(peer_dir, offline_dir):
    f = Findings()
    estimates, n_estimates = compare_estimates(rows(f"{peer_dir}/estimates.csv"), rows(f"{offline_dir}/estimates.csv"), f)
    n_residuals = compare_residuals(rows(f"{peer_dir}/residuals.csv"), rows(f"{offline_dir}/residuals.csv"), f)
    newest = rows(f"{peer_dir}/windows_newest.csv")
    f.check(len(newest) > 0, "no smoothed window arrived")
    n_states = compare_windows(newest, rows(f"{peer_dir}/windows.csv"), estimates, rows(f"{offline_dir}/estimates.csv"), f)
    print(f"compared {n_estimates} estimates, {n_residuals} residuals, {len(newest)} windows' newest states and "
          f"{n_states} states of the last windows with {offline_dir}: {len(f.problems)} problems")
    for p in f.problems:
        print("  " + p)
    return 0 if not f.problems else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
