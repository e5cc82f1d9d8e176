#!/usr/bin/env python3
"""install.outside_project: `cmake --install` gives a package that a project outside the tree
finds with find_package(canyon) (and with pkg-config), and the program built against it
(outside_project/fgo_tc_on_a_log.cpp, the one docs/library.md shows) gives, bit for bit, the
real-time FGO-TC estimates canyon-offline records on the same simulated log."""
import argparse
import csv
import os
import pathlib
import shutil
import subprocess
import sys


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


def estimates(text):
    rows = []
    for line in text.splitlines():
        t, x, y, z = line.split(",")
        rows.append((int(t), float(x), float(y), float(z)))
    return rows


def offline_estimates(recording):
    with open(recording / "estimates.csv", newline="") as f:
        return [(int(r["time_ns"]), float(r["x"]), float(r["y"]), float(r["z"]))
                for r in csv.DictReader(f) if r["estimator"] == "fgo-tc" and r["kind"] == "realtime"]


def compare(name, got, want):
    if not want:
        sys.exit("canyon-offline recorded no fgo-tc estimates: nothing to compare")
    if len(got) != len(want):
        sys.exit(f"{name}: {len(got)} estimates, canyon-offline {len(want)}")
    for i, (g, w) in enumerate(zip(got, want)):
        if g != w:
            sys.exit(f"{name}: estimate {i} is {g}, canyon-offline's is {w}")
    print(f"{name}: {len(got)} estimates equal to canyon-offline's")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--build", required=True, type=pathlib.Path)
    p.add_argument("--project", required=True, type=pathlib.Path)
    p.add_argument("--work", required=True, type=pathlib.Path)
    p.add_argument("--sim", required=True)
    p.add_argument("--offline", required=True)
    a = p.parse_args()

    shutil.rmtree(a.work, ignore_errors=True)
    prefix = a.work / "prefix"
    run(["cmake", "--install", a.build, "--prefix", prefix], stdout=subprocess.DEVNULL)
    for f in ["lib/cmake/canyon/canyonConfig.cmake", "lib/cmake/canyon/canyonConfigVersion.cmake",
              "lib/pkgconfig/canyon.pc", "include/canyon/solver/estimation/estimator.h"]:
        if not (prefix / f).is_file():
            sys.exit(f"the install has no {f}")

    log = a.work / "drive.log"
    run([a.sim, "--duration", "90", "--output", log], stdout=subprocess.DEVNULL)
    recording = a.work / "recording"
    run([a.offline, log, "-e", "fgo-tc", "-w", "10", "--record", recording, "--quiet-issues"],
        stdout=subprocess.DEVNULL)
    want = offline_estimates(recording)

    # find_package(canyon) from a project that knows only the install prefix.
    outside = a.work / "outside-build"
    env = dict(os.environ, CCACHE_DISABLE="1")
    run(["cmake", "-S", a.project, "-B", outside, f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"],
        stdout=subprocess.DEVNULL, env=env)
    run(["cmake", "--build", outside], stdout=subprocess.DEVNULL, env=env)
    out = run([outside / "fgo_tc_on_a_log", log, "10"], capture_output=True, text=True).stdout
    compare("find_package(canyon)", estimates(out), want)

    # pkg-config, for builds without CMake.
    pc_env = dict(os.environ, PKG_CONFIG_PATH=str(prefix / "lib" / "pkgconfig"))
    flags = run(["pkg-config", "--cflags", "--libs", "canyon"], capture_output=True, text=True, env=pc_env).stdout.split()
    program = a.work / "fgo_tc_on_a_log_pkg_config"
    run(["c++", "-O2", a.project / "fgo_tc_on_a_log.cpp", "-o", program] + flags)
    out = run([program, log, "10"], capture_output=True, text=True).stdout
    compare("pkg-config canyon", estimates(out), want)


if __name__ == "__main__":
    main()
