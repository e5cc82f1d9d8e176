#!/usr/bin/env python3
"""Checks docker/test makes on canyon recordings (docs/recording-format.md).

Each subcommand prints one line saying what it found and exits 0 when the property holds, 1 when
it does not and 2 when a file cannot be read. Columns are found by name, as the format requires.

  count      REC VEHICLE ESTIMATOR            real-time rows of one estimator (for polling)
  resume     REC VEHICLE LOG                  GNSS epochs of LOG up to the newest one recorded
                                              (the 0-based epoch a replay resumes at)
  epochs     REC VEHICLE REFERENCE [KIND...]  every reference row (estimator, kind, time) arrived once
  positions  REC VEHICLE REFERENCE TOLERANCE_M real-time positions equal the reference's
  same       REC VEHICLE REFERENCE [KIND...]  every reference row has a row in REC with the same
                                              text in every cell but vehicle_id (exact: the
                                              writer's numbers round-trip)
  same-state REC VEHICLE REFERENCE [KIND...]  the same, window_s excepted (a reference run that
                                              reproduces a window change labels every row with
                                              the last window)
  switched   REC VEHICLE ESTIMATOR LOG        GNSS epochs of LOG before the first real-time row
                                              whose window is not the first row's (the 0-based
                                              epoch a window change applied before)
  accepted   REC VEHICLE LOG MAX_REJECTED     the vehicle's last status: the server took every
                                              IMU, GNSS and FIX record of LOG once (received
                                              minus rejected), rejecting at most MAX_REJECTED
  window     REC VEHICLE ESTIMATOR FROM TO     the window switched once, FROM -> TO, mid-stream
  unchanged  REC VEHICLE ESTIMATOR WINDOW      every real-time row has this window
  consistent REC                               three tables, one header each, every row complete
  prefix     SNAPSHOT REC                      each table of SNAPSHOT is a prefix of REC's
"""

import collections
import csv
import itertools
import math
import os
import sys

TABLES = ("estimates.csv", "residuals.csv", "status.csv")


class Unreadable(Exception):
    pass


def read_table(directory, name):
    path = os.path.join(directory, name)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = [r for r in csv.reader(f) if r]
    except OSError as e:
        raise Unreadable(f"{path}: {e.strerror}")
    if not rows:
        raise Unreadable(f"{path}: no header line")
    return path, rows[0], rows[1:]


def estimates(directory, vehicle=None):
    """Rows of estimates.csv as dicts, of one vehicle when given (the reference has its own id)."""
    path, header, rows = read_table(directory, "estimates.csv")
    out = []
    for number, row in enumerate(rows, start=2):
        if len(row) != len(header):
            raise Unreadable(f"{path}:{number}: {len(row)} cells, header has {len(header)}")
        record = dict(zip(header, row))
        if vehicle is None or record["vehicle_id"] == vehicle:
            out.append(record)
    return out


def key(row):
    return (row["estimator"], row["kind"], int(row["time_ns"]))


def cmd_count(rec, vehicle, estimator):
    n = sum(1 for r in estimates(rec, vehicle) if r["estimator"] == estimator and r["kind"] == "realtime")
    print(n)
    return 0


def cmd_resume(rec, vehicle, log):
    recorded = [int(r["time_ns"]) for r in estimates(rec, vehicle) if r["kind"] == "realtime"]
    newest = max(recorded) if recorded else -1
    # An epoch is a distinct time of GNSS and FIX records (docs/log-format.md), as replay counts them.
    times = set()
    try:
        with open(log, encoding="utf-8") as f:
            for line in f:
                fields = line.split()
                if len(fields) >= 2 and fields[0] in ("GNSS", "FIX"):
                    times.add(int(fields[1]))
    except OSError as e:
        raise Unreadable(f"{log}: {e.strerror}")
    print(sum(1 for t in times if t <= newest))
    return 0


def cmd_epochs(rec, vehicle, reference, *kinds):
    kinds = kinds or ("realtime",)
    got = collections.Counter(key(r) for r in estimates(rec, vehicle) if r["kind"] in kinds)
    want = collections.Counter(key(r) for r in estimates(reference) if r["kind"] in kinds)
    if not want:
        print(f"reference {reference} has no {'/'.join(kinds)} rows")
        return 1
    missing = sorted(set(want) - set(got))
    extra = sorted(set(got) - set(want))
    duplicated = sorted(k for k, n in got.items() if n > 1)
    print(f"{sum(got.values())} rows of {vehicle} ({'/'.join(kinds)}), reference {sum(want.values())}: "
          f"{len(missing)} missing, {len(duplicated)} duplicated, {len(extra)} not in the reference"
          + (f"; first missing {missing[0]}" if missing else "")
          + (f"; first duplicated {duplicated[0]}" if duplicated else "")
          + (f"; first extra {extra[0]}" if extra else ""))
    return 0 if not missing and not duplicated and not extra else 1


def cmd_positions(rec, vehicle, reference, tolerance):
    tolerance = float(tolerance)
    want = {key(r): r for r in estimates(reference) if r["kind"] == "realtime"}
    worst, worst_key, compared = 0.0, None, 0
    for r in estimates(rec, vehicle):
        if r["kind"] != "realtime" or key(r) not in want:
            continue
        ref = want[key(r)]
        d = math.sqrt(sum((float(r[c]) - float(ref[c])) ** 2 for c in ("x", "y", "z")))
        compared += 1
        if d > worst:
            worst, worst_key = d, key(r)
    if compared == 0:
        print(f"no real-time rows of {vehicle} to compare with {reference}")
        return 1
    print(f"{compared} real-time positions compared: largest difference {worst:.3g} m"
          + (f" at {worst_key}" if worst_key else "") + f" (tolerance {tolerance:g} m)")
    return 0 if worst <= tolerance else 1


def cmd_same(rec, vehicle, reference, *kinds, ignored=("vehicle_id",)):
    kinds = kinds or ("realtime",)
    got = {key(r): r for r in estimates(rec, vehicle) if r["kind"] in kinds}
    want = [r for r in estimates(reference) if r["kind"] in kinds]
    if not want:
        print(f"reference {reference} has no {'/'.join(kinds)} rows")
        return 1
    missing, differing = [], []
    for ref in want:
        row = got.get(key(ref))
        if row is None:
            missing.append(key(ref))
            continue
        columns = [c for c in ref if c not in ignored and row.get(c) != ref[c]]
        if columns:
            c = columns[0]
            differing.append(f"{key(ref)} {c} {row.get(c)} != {ref[c]}")
    print(f"{len(want) - len(missing)} {'/'.join(kinds)} rows of {vehicle} compared with {reference}: "
          f"{len(differing)} differ, {len(missing)} missing"
          + (f"; first difference {differing[0]}" if differing else "")
          + (f"; first missing {missing[0]}" if missing else ""))
    return 0 if not missing and not differing else 1


def cmd_same_state(rec, vehicle, reference, *kinds):
    return cmd_same(rec, vehicle, reference, *kinds, ignored=("vehicle_id", "window_s"))


def cmd_switched(rec, vehicle, estimator, log):
    rows = [r for r in estimates(rec, vehicle) if r["estimator"] == estimator and r["kind"] == "realtime"]
    rows.sort(key=lambda r: int(r["time_ns"]))
    first_other = next((int(r["time_ns"]) for r in rows if r["window_s"] != rows[0]["window_s"]), None)
    if first_other is None:
        print(f"{estimator} of {vehicle}: the window never changed")
        return 1
    times = []
    try:
        with open(log, encoding="utf-8") as f:
            times = [int(line.split()[1]) for line in f if line.startswith("GNSS")]
    except OSError as e:
        raise Unreadable(f"{log}: {e.strerror}")
    print(sum(1 for t in times if t < first_other))
    return 0


def log_counts(log):
    """IMU records, GNSS epochs and FIX records of a canonical log (what replay sends)."""
    counts = collections.Counter()
    try:
        with open(log, encoding="utf-8") as f:
            for line in f:
                fields = line.split()
                if fields and fields[0] in ("IMU", "GNSS", "FIX"):
                    counts[fields[0]] += 1
    except OSError as e:
        raise Unreadable(f"{log}: {e.strerror}")
    return counts


def cmd_accepted(rec, vehicle, log, max_rejected):
    path, header, rows = read_table(rec, "status.csv")
    mine = [dict(zip(header, r)) for r in rows if dict(zip(header, r)).get("vehicle_id") == vehicle]
    if not mine:
        print(f"{path}: no status of {vehicle}")
        return 1
    last = mine[-1]
    sent = log_counts(log)
    received = {"IMU": int(last["received_imu"]), "GNSS": int(last["received_gnss"]), "FIX": int(last["received_fix"])}
    rejected = int(last["rejected"])
    text = ", ".join(f"{k} {received[k]} received of {sent[k]} in the log" for k in ("IMU", "GNSS", "FIX"))
    print(f"last status of {vehicle}: {text}, {rejected} rejected (at most {max_rejected})")
    every_one_taken = sum(received.values()) - rejected == sum(sent.values())
    return 0 if every_one_taken and all(received[k] >= sent[k] for k in sent) and rejected <= int(max_rejected) else 1


def realtime_windows(rec, vehicle, estimator):
    rows = [r for r in estimates(rec, vehicle) if r["estimator"] == estimator and r["kind"] == "realtime"]
    rows.sort(key=lambda r: int(r["time_ns"]))
    return [float(r["window_s"]) for r in rows]


def cmd_window(rec, vehicle, estimator, before, after):
    before, after = float(before), float(after)
    windows = realtime_windows(rec, vehicle, estimator)
    runs = [(w, sum(1 for _ in group)) for w, group in itertools.groupby(windows)]
    text = " -> ".join(f"{w:g} s x{n}" for w, n in runs) or "no rows"
    print(f"{estimator} of {vehicle}: {text}")
    return 0 if [w for w, _ in runs] == [before, after] else 1


def cmd_unchanged(rec, vehicle, estimator, window):
    windows = realtime_windows(rec, vehicle, estimator)
    others = sorted(set(w for w in windows if w != float(window)))
    print(f"{estimator} of {vehicle}: {len(windows)} rows, other windows: {others or 'none'}")
    return 0 if windows and not others else 1


def cmd_consistent(rec):
    problems, summary = [], []
    for name in TABLES:
        path = os.path.join(rec, name)
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError as e:
            problems.append(f"{path}: {e.strerror}")
            continue
        if data and not data.endswith(b"\n"):
            problems.append(f"{path}: last line is cut off")
        _, header, rows = read_table(rec, name)
        repeated = sum(1 for r in rows if r == header)
        if repeated:
            problems.append(f"{path}: header repeated {repeated} times")
        for number, row in enumerate(rows, start=2):
            if len(row) != len(header):
                problems.append(f"{path}:{number}: {len(row)} cells, header has {len(header)}")
                break
        summary.append(f"{name} {len(rows)} rows")
    print("; ".join(problems) if problems else ", ".join(summary))
    return 1 if problems else 0


def cmd_prefix(snapshot, rec):
    problems, summary = [], []
    for name in TABLES:
        try:
            with open(os.path.join(snapshot, name), "rb") as f:
                before = f.read()
            with open(os.path.join(rec, name), "rb") as f:
                now = f.read()
        except OSError as e:
            problems.append(f"{e.filename}: {e.strerror}")
            continue
        kept, total = before.count(b"\n"), now.count(b"\n")
        if not now.startswith(before):
            problems.append(f"{name}: the {kept} lines written before the restart changed")
        else:
            summary.append(f"{name} kept {kept} lines, added {total - kept}")
    print("; ".join(problems) if problems else ", ".join(summary))
    return 1 if problems else 0


COMMANDS = {
    "count": (cmd_count, 3), "resume": (cmd_resume, 3), "epochs": (cmd_epochs, 3), "positions": (cmd_positions, 4),
    "window": (cmd_window, 5), "unchanged": (cmd_unchanged, 4), "consistent": (cmd_consistent, 1),
    "prefix": (cmd_prefix, 2), "same": (cmd_same, 3), "same-state": (cmd_same_state, 3),
    "switched": (cmd_switched, 4), "accepted": (cmd_accepted, 4),
}


def main(argv):
    if len(argv) < 2 or argv[1] not in COMMANDS:
        print(__doc__, file=sys.stderr)
        return 2
    command, arity = COMMANDS[argv[1]]
    args = argv[2:]
    if len(args) < arity or (command not in (cmd_epochs, cmd_same, cmd_same_state) and len(args) != arity):
        print(f"recording_check {argv[1]}: expected {arity} arguments, got {len(args)}", file=sys.stderr)
        return 2
    try:
        return command(*args)
    except (Unreadable, KeyError, ValueError) as e:
        print(f"unreadable recording: {e}")
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
