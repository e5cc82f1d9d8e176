#!/usr/bin/env python3
"""Self-test of recording_check.py: each check passes on a good recording and fails on one that
has the fault it is there to find (a lost row, a duplicated row, a moved position, no window
change, a cut-off line, a repeated header, rows rewritten by a restart, a wrong count, a sample
the server did not take). docker/test runs it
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


def printed(*args):
    return subprocess.run(CHECK + list(args), capture_output=True, text=True).stdout.strip()


def write_status(directory, vehicle, rows):
    """status.csv of (received_imu, received_gnss, received_fix, rejected) rows, in order."""
    with open(os.path.join(directory, "status.csv"), "w") as f:
        f.write("vehicle_id,time_ns,estimator,window_s,received_imu,received_gnss,received_fix,rejected\n")
        for i, (imu, gnss, fix, rejected) in enumerate(rows):
            f.write(f"{vehicle},{1000 * (i + 1)},fgo-tc,10,{imu},{gnss},{fix},{rejected}\n")


def moved_by(tmp, rows, x):
    """A recording of `rows` whose last position x is written as the text `x`."""
    directory = os.path.join(tmp, "moved_" + x)
    write_recording(directory, "car", rows[:-1] + [rows[-1][:3] + (x,)])
    return directory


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
        for what, directory, want in (("count of real-time rows", good, "3"), ("count after a lost row", lost, "2"),
                                      ("count of another vehicle", ref, "0")):
            got = printed("count", directory, "car", "fgo-tc")
            if got != want:
                failures.append(f"{what}: printed {got!r}, expected {want}")

        expect("same rows as the reference", 0, "same", good, "car", ref)
        expect("same rows, a position 1e-9 m off", 1, "same", moved_by(tmp, base, "1.000000001"), "car", ref)
        expect("same rows, one lost", 1, "same", lost, "car", ref)
        finals = base + [("fgo-tc", "final", t, 1.0) for t in (1000, 2000, 3000)]
        write_recording(os.path.join(tmp, "finals_ref"), "offline", finals)
        write_recording(os.path.join(tmp, "finals_off"), "car", finals[:-1] + [("fgo-tc", "final", 3000, 1.5)])
        expect("same final rows, one moved", 1, "same", os.path.join(tmp, "finals_off"), "car",
               os.path.join(tmp, "finals_ref"), "final")
        expect("same real-time rows, finals not asked for", 0, "same", os.path.join(tmp, "finals_off"), "car",
               os.path.join(tmp, "finals_ref"), "realtime")
        log = os.path.join(tmp, "log")
        with open(log, "w") as f:
            f.write("canyon-log 1\nIMU 500 0 0 9.8 0 0 0\nIMU 1000 0 0 9.8 0 0 0\nGNSS 1000 0\nFIX 1000 1 2 3 1 5\n"
                    "IMU 1500 0 0 9.8 0 0 0\nGNSS 2000 0\nIMU 2500 0 0 9.8 0 0 0\nGNSS 3000 0\nGNSS 4000 0\n")
        resumed = subprocess.run(CHECK + ["resume", lost, "car", log], capture_output=True, text=True).stdout
        if resumed.strip() != "3":
            failures.append(f"resume after epochs 1000..3000 of 4: printed {resumed.strip()!r}, expected 3")

        # fgo-tc switches 10 -> 5 at 2000: GNSS epoch 1000 comes before it
        got = printed("switched", switched, "car", "fgo-tc", log)
        if got != "1":
            failures.append(f"switched at the second epoch: printed {got!r}, expected 1")
        expect("switched without a change", 1, "switched", good, "car", "fgo-tc", log)
        expect("same-state ignores the window", 0, "same-state", switched, "car", ref)
        expect("same compares the window", 1, "same", switched, "car", ref)
        expect("same-state, a position 1e-9 m off", 1, "same-state", moved_by(tmp, base, "1.000000001"), "car", ref)

        counted = os.path.join(tmp, "counted")
        shutil.copytree(good, counted)
        write_status(counted, "car", [(2, 1, 0, 0), (4, 4, 1, 0)])
        expect("every sample of the log taken", 0, "accepted", counted, "car", log, "0")
        expect("status of another vehicle", 1, "accepted", counted, "truck", log, "0")
        write_status(counted, "car", [(4, 4, 1, 0), (3, 4, 1, 0)])
        expect("an IMU sample not received (the last status counts)", 1, "accepted", counted, "car", log, "0")
        write_status(counted, "car", [(4, 5, 1, 1)])
        expect("an epoch received twice, refused once", 0, "accepted", counted, "car", log, "1")
        expect("more rejections than allowed", 1, "accepted", counted, "car", log, "0")
        write_status(counted, "car", [(4, 4, 1, 1)])
        expect("an epoch rejected, none sent again", 1, "accepted", counted, "car", log, "1")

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
