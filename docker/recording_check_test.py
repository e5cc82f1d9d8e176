#!/usr/bin/env python3
"""Self-test of recording_check.py: each check passes on a good recording and fails on one that
has the fault it is there to find (a lost row, a duplicated row, a moved position, no window
change, a cut-off line, a repeated header, rows rewritten by a restart). docker/test runs it
first, so a check that could not fail is caught before it is trusted."""

import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = [sys.executable, os.path.join(HERE, "recording_check.py")]
HEADER = "vehicle_id,estimator,kind,time_ns,x,y,z,window_s\n"


def write_recording(directory, vehicle, rows, windows=None):
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "estimates.csv"), "w") as f:
        f.write(HEADER)
        for i, (estimator, kind, t, x) in enumerate(rows):
            window = windows[i] if windows else (0 if estimator.startswith("ekf") else 10)
            f.write(f"{vehicle},{estimator},{kind},{t},{x},2,3,{window}\n")
    for name, header in (("residuals.csv", "vehicle_id,estimator,time_ns,system,prn,residual_m\n"),
                         ("status.csv", "vehicle_id,time_ns,estimator,window_s\n")):
        with open(os.path.join(directory, name), "w") as f:
            f.write(header)
            f.write(f"{vehicle},1000,fgo-tc,10\n" if name == "status.csv" else f"{vehicle},fgo-tc,1000,G,5,0.5\n")


def run(*args):
    return subprocess.run(CHECK + list(args), capture_output=True, text=True).returncode


def main():
    failures = []

    def expect(what, code, *args):
        got = run(*args)
        if got != code:
            failures.append(f"{what}: exit {got}, expected {code}")

    tmp = tempfile.mkdtemp(prefix="recording-check-test.")
    try:
        base = [("ekf-tc", "realtime", t, 1.0) for t in (1000, 2000, 3000)]
        base += [("fgo-tc", "realtime", t, 1.0) for t in (1000, 2000, 3000)]
        ref, good = os.path.join(tmp, "ref"), os.path.join(tmp, "good")
        write_recording(ref, "offline", base)
        write_recording(good, "car", base)
        expect("epochs of an identical recording", 0, "epochs", good, "car", ref)
        expect("epochs of another vehicle", 1, "epochs", good, "truck", ref)
        lost = os.path.join(tmp, "lost")
        write_recording(lost, "car", base[:-1])
        expect("epochs with a lost row", 1, "epochs", lost, "car", ref)
        twice = os.path.join(tmp, "twice")
        write_recording(twice, "car", base + base[-1:])
        expect("epochs with a duplicated row", 1, "epochs", twice, "car", ref)

        expect("positions of an identical recording", 0, "positions", good, "car", ref, "1e-3")
        moved = os.path.join(tmp, "moved")
        write_recording(moved, "car", base[:-1] + [("fgo-tc", "realtime", 3000, 1.01)])
        expect("positions 1 cm off", 1, "positions", moved, "car", ref, "1e-3")

        expect("no window change", 1, "window", good, "car", "fgo-tc", "10", "5")
        expect("window unchanged", 0, "unchanged", good, "car", "fgo-tc", "10")
        switched = os.path.join(tmp, "switched")
        write_recording(switched, "car", base, [0, 0, 0, 10, 5, 5])
        expect("window change 10 -> 5", 0, "window", switched, "car", "fgo-tc", "10", "5")
        expect("window changed is not unchanged", 1, "unchanged", switched, "car", "fgo-tc", "10")
        back = os.path.join(tmp, "back")
        write_recording(back, "car", base + [("fgo-tc", "realtime", 4000, 1.0)], [0, 0, 0, 10, 5, 5, 10])
        expect("window that switched back", 1, "window", back, "car", "fgo-tc", "10", "5")
        expect("count of real-time rows", 0, "count", good, "car", "fgo-tc")
        log = os.path.join(tmp, "log")
        with open(log, "w") as f:
            f.write("canyon-log 1\nGNSS 1000 0\nFIX 1000 1 2 3 1 5\nGNSS 2000 0\nGNSS 3000 0\nGNSS 4000 0\n")
        resumed = subprocess.run(CHECK + ["resume", lost, "car", log], capture_output=True, text=True).stdout
        if resumed.strip() != "3":
            failures.append(f"resume after epochs 1000..3000 of 4: printed {resumed.strip()!r}, expected 3")

        expect("consistent recording", 0, "consistent", good)
        cut = os.path.join(tmp, "cut")
        shutil.copytree(good, cut)
        with open(os.path.join(cut, "estimates.csv"), "a") as f:
            f.write("car,fgo-tc,realtime,4000,1")
        expect("recording with a cut-off line", 1, "consistent", cut)
        header_twice = os.path.join(tmp, "header_twice")
        shutil.copytree(good, header_twice)
        with open(os.path.join(header_twice, "status.csv"), "a") as f:
            f.write("vehicle_id,time_ns,estimator,window_s\n")
        expect("recording with a repeated header", 1, "consistent", header_twice)
        expect("recording without its tables", 1, "consistent", os.path.join(tmp, "none"))

        grown = os.path.join(tmp, "grown")
        shutil.copytree(good, grown)
        with open(os.path.join(grown, "estimates.csv"), "a") as f:
            f.write("car,fgo-tc,realtime,4000,1,2,3,10\n")
        expect("rows appended after a restart", 0, "prefix", good, grown)
        expect("rows rewritten by a restart", 1, "prefix", moved, good)
    finally:
        shutil.rmtree(tmp)

    for f in failures:
        print("FAIL", f)
    print(f"recording_check self-test: {'all checks can pass and fail' if not failures else f'{len(failures)} wrong'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
