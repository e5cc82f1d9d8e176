"""The paper's Figs. 10-12: per constellation, the histogram of pseudorange residuals (or true
errors) in a window and the fitted three-component Gaussian mixture, with its components
(weight, mean, sigma) in a table inside each panel.

usage: plot_residuals.py --histograms H.csv --curves C.csv --components M.csv --figure ID --out PNG
"""
import argparse
from collections import OrderedDict

from plot_common import fail, numbers, plt, read_rows, save


def by_panel(rows, figure):
    panels = OrderedDict()
    for r in rows:
        if r["figure"] == figure:
            panels.setdefault(r["panel"], []).append(r)
    return panels


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--histograms", required=True)
    p.add_argument("--curves", required=True)
    p.add_argument("--components", required=True)
    p.add_argument("--figure", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()

    bins = by_panel(read_rows(a.histograms, ["figure", "panel", "bin_lower_m", "bin_upper_m", "count"]), a.figure)
    curves = by_panel(read_rows(a.curves, ["figure", "panel", "x_m", "count"]), a.figure)
    components = by_panel(read_rows(a.components, ["figure", "panel", "source", "window_s", "start_s", "end_s",
                                                   "samples", "component", "weight", "mean_m", "sigma_m"]), a.figure)
    if not bins:
        fail("%s: no histogram for figure %s" % (a.histograms, a.figure))

    figure, panels = plt.subplots(1, len(bins), figsize=(6.5 * len(bins), 5), squeeze=False)
    for axes, (panel, rows) in zip(panels[0], bins.items()):
        lower = numbers(rows, "bin_lower_m")
        upper = numbers(rows, "bin_upper_m")
        axes.bar(lower, numbers(rows, "count"), width=[u - l for l, u in zip(lower, upper)], align="edge",
                 color="lightgray", edgecolor="gray", linewidth=0.5, label="histogram")
        curve = curves.get(panel, [])
        axes.plot(numbers(curve, "x_m"), numbers(curve, "count"), color="tab:blue", linewidth=1.6,
                  label="fitted GMM")
        counts = numbers(rows, "count")
        axes.set_ylim(0, 1.75 * max(counts + [1]))  # headroom for the component table
        comps = components.get(panel, [])
        if comps:
            first = comps[0]
            axes.set_title("%s %s: %s samples, %s s up to t = %.1f s" % (
                panel, first["source"], first["samples"], first["window_s"], float(first["end_s"])), fontsize=10)
            table = axes.table(cellText=[["%.3f" % float(c["weight"]), "%.2f" % float(c["mean_m"]),
                                          "%.2f" % float(c["sigma_m"])] for c in comps],
                               colLabels=["weight", "mean (m)", "sigma (m)"],
                               rowLabels=[c["component"] for c in comps], loc="upper right",
                               colWidths=[0.16, 0.16, 0.16], zorder=5)
            table.auto_set_font_size(False)
            table.set_fontsize(8)
        axes.set_xlabel("pseudorange %s (m)" % ("error" if comps and comps[0]["source"] == "true errors"
                                                 else "residual"))
        axes.set_ylabel("count per bin")
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8, loc="upper left")
    figure.tight_layout()
    save(figure, a.out)


if __name__ == "__main__":
    main()
