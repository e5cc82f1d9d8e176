"""The paper's Fig. 8: 2D error over time of one FGO at several window sizes (top: real-time
estimates, bottom: smoothed), with the residual windows shaded.

usage: plot_window_sweep.py --errors sweep_errors.csv --estimator fgo-tc [--shade START,END,LABEL ...] --out PNG
"""
import argparse
from collections import OrderedDict

from plot_common import fail, numbers, plt, read_rows, save

SHADES = ["tab:red", "tab:green", "tab:purple", "tab:orange"]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--errors", required=True)
    p.add_argument("--estimator", required=True)
    p.add_argument("--shade", action="append", default=[], help="START,END,LABEL in seconds")
    p.add_argument("--out", required=True)
    a = p.parse_args()

    rows = read_rows(a.errors, ["window", "kind", "time_s", "error_m"])
    if not rows:
        fail("%s: no errors to plot" % a.errors)
    figure, panels = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    for axes, kind, title in zip(panels, ["realtime", "smoothed"], ["real-time", "smoothed"]):
        groups = OrderedDict()
        for r in rows:
            if r["kind"] == kind:
                groups.setdefault(r["window"], []).append(r)
        for window, group in groups.items():
            axes.plot(numbers(group, "time_s"), numbers(group, "error_m"), linewidth=1.0, label="window " + window)
        for i, shade in enumerate(a.shade):
            try:
                start, end, label = shade.split(",", 2)
                axes.axvspan(float(start), float(end), color=SHADES[i % len(SHADES)], alpha=0.12, label=label)
            except ValueError:
                fail("--shade %r: expected START,END,LABEL" % shade)
        axes.set_ylabel("2D error (m)")
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8, ncol=3)
        axes.set_title("%s 2D error by window size, %s estimates" % (a.estimator, title))
    panels[-1].set_xlabel("time since the first truth point (s)")
    figure.tight_layout()
    save(figure, a.out)


if __name__ == "__main__":
    main()
