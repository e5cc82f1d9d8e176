"""Shared by canyon-eval's plotting scripts: reading the CSV tables canyon-eval writes, the
non-interactive Agg backend, and the paper's colours (truth black, EKF red, FGO blue).

The scripts only draw: every number comes from the CSV files, computed by canyon-eval in C++.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display: write PNG files only
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def fail(message):
    """Exit with a message naming the script; canyon-eval reports the exit status."""
    sys.stderr.write("%s: %s\n" % (sys.argv[0], message))
    sys.exit(1)


def read_rows(path, columns):
    """Rows of a CSV file as dicts; the header must hold every name in `columns`."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                fail("%s: missing column(s) %s" % (path, ", ".join(missing)))
            return list(reader)
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))


def numbers(rows, column):
    return [float(r[column]) for r in rows]


def series_style(name, kind):
    """Colour and line style of an estimator's series (kind: realtime, smoothed, truth)."""
    if kind == "truth":
        return {"color": "black", "linestyle": "-", "linewidth": 1.6}
    if kind == "smoothed":
        return {"color": "tab:cyan", "linestyle": "--", "linewidth": 1.2}
    if name.startswith("ekf"):
        # Wider and underneath: where the real-time FGO equals the EKF, red edges stay visible.
        return {"color": "tab:red", "linestyle": "-", "linewidth": 2.6, "zorder": 1}
    return {"color": "tab:blue", "linestyle": "-", "linewidth": 1.0, "zorder": 2}


def series_label(name, kind):
    if kind == "truth":
        return "reference (truth)"
    if name.startswith("ekf"):
        return name + " (filtered)"
    return "%s (%s)" % (name, "real-time" if kind == "realtime" else "smoothed")


def save(figure, path):
    try:
        figure.savefig(path, dpi=110)
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    plt.close(figure)
