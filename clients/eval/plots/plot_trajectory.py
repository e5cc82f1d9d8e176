"""The paper's Figs. 4 and 5 for one coupling (LC or TC): left, the trajectories in ENU of every
estimator against the reference; right, their 2D error over time.

usage: plot_trajectory.py --tracks enu_tracks.csv --errors errors_2d.csv --coupling TC --out PNG
"""
import argparse
from collections import OrderedDict

from plot_common import fail, numbers, plt, read_rows, save, series_label, series_style


def grouped(rows, coupling):
    groups = OrderedDict()
    for r in rows:
        if r["kind"] == "truth" or r["coupling"] == coupling:
            groups.setdefault((r["series"], r["kind"]), []).append(r)
    return groups


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--tracks", required=True)
    p.add_argument("--errors", required=True)
    p.add_argument("--coupling", required=True, choices=["LC", "TC"])
    p.add_argument("--out", required=True)
    a = p.parse_args()

    tracks = grouped(read_rows(a.tracks, ["series", "coupling", "kind", "east_m", "north_m"]), a.coupling)
    errors = grouped(read_rows(a.errors, ["series", "coupling", "kind", "time_s", "error_m"]), a.coupling)
    if len(tracks) < 2:
        fail("%s: no %s estimates to plot" % (a.tracks, a.coupling))

    figure, (left, right) = plt.subplots(1, 2, figsize=(13, 5.5))
    for (name, kind), rows in tracks.items():
        left.plot(numbers(rows, "east_m"), numbers(rows, "north_m"), label=series_label(name, kind),
                  **series_style(name, kind))
    left.set_xlabel("east (m)")
    left.set_ylabel("north (m)")
    left.set_aspect("equal", adjustable="datalim")
    left.grid(True, alpha=0.3)
    left.legend(fontsize=8)
    left.set_title("%s trajectories in ENU" % a.coupling)

    for (name, kind), rows in errors.items():
        right.plot(numbers(rows, "time_s"), numbers(rows, "error_m"), label=series_label(name, kind),
                   **series_style(name, kind))
    right.set_xlabel("time since the first truth point (s)")
    right.set_ylabel("2D error (m)")
    right.grid(True, alpha=0.3)
    right.legend(fontsize=8)
    right.set_title("%s 2D error" % a.coupling)
    figure.tight_layout()
    save(figure, a.out)


if __name__ == "__main__":
    main()
