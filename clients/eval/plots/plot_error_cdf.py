"""Empirical CDF of the 2D error of every estimator (real-time, and smoothed for the FGOs).

usage: plot_error_cdf.py --cdf error_cdf.csv --out PNG
"""
import argparse
from collections import OrderedDict

from plot_common import fail, numbers, plt, read_rows, save, series_label, series_style

# Six series on one axis: EKFs in reds (wide, underneath), FGOs in blues and greens, smoothed dashed.
COLOURS = {
    ("ekf", "LC", "realtime"): "lightcoral", ("ekf", "TC", "realtime"): "darkred",
    ("fgo", "LC", "realtime"): "tab:green", ("fgo", "LC", "smoothed"): "yellowgreen",
    ("fgo", "TC", "realtime"): "tab:blue", ("fgo", "TC", "smoothed"): "tab:cyan",
}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--cdf", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()

    groups = OrderedDict()
    for r in read_rows(a.cdf, ["series", "coupling", "kind", "error_m", "fraction"]):
        groups.setdefault((r["series"], r["coupling"], r["kind"]), []).append(r)
    if not groups:
        fail("%s: no errors to plot" % a.cdf)

    figure, axes = plt.subplots(figsize=(8, 5.5))
    for (name, coupling, kind), rows in groups.items():
        style = series_style(name, kind)
        style["color"] = COLOURS[(name[:3], coupling, kind)]
        axes.step(numbers(rows, "error_m"), numbers(rows, "fraction"), where="post",
                  label=series_label(name, kind), **style)
    axes.set_xlabel("2D error (m)")
    axes.set_ylabel("fraction of epochs")
    axes.set_ylim(0, 1.01)
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8, loc="lower right")
    axes.set_title("Cumulative distribution of the 2D error")
    figure.tight_layout()
    save(figure, a.out)


if __name__ == "__main__":
    main()
