#!/usr/bin/env python3
"""Figures of a consistencyTest run (the seed paper's figures 4-12 for the 1D setups).

Reads <case>/postProcessing/consistencyTest/summary.csv and, for every setup (distribution,
hFactor, function), the per-particle CSVs it names. Writes one PNG per setup into the case:
  1D   <distribution>_h<hFactor>_<function>.png, two panels: f and f' of every method (markers)
       against the exact curve (from <distribution>/exact/<function>.csv, a fine sampling)
  2D+  the same name: per method, maps of log10 errF and log10 errG at the particles (x, y)
Usage: plotConsistency.py [-case DIR]   (matplotlib with the Agg backend: no display needed)
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    sys.exit("plotConsistency.py: matplotlib is missing (%s): install Debian's python3-matplotlib "
             "with etc/installDependencies" % e)

MARKERS = ["o", "s", "^", "v", "D", "x", "+", "*", "<", ">", "p", "h"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, key):
    return [float(r[key]) for r in rows]


def setups(summary):
    """Setups in file order: (distribution, hFactor, function) -> rows (one per method)."""
    out = {}
    for r in summary:
        out.setdefault((r["distribution"], r["hFactor"], r["function"]), []).append(r)
    return out


def h_name(h):
    return "%g" % float(h)


def plot_1d(base, key, rows, png):
    dist, h, function = key
    fig, (ax_f, ax_g) = plt.subplots(1, 2, figsize=(12, 4.8))
    exact_file = os.path.join(base, dist, "exact", function + ".csv")
    if os.path.exists(exact_file):
        ex = read_csv(exact_file)
        x = column(ex, "x")
        ax_f.plot(x, column(ex, "f"), "k-", lw=1.2, label="exact")
        ax_g.plot(x, column(ex, "dfdx"), "k-", lw=1.2, label="exact")
    for k, r in enumerate(rows):
        data = read_csv(os.path.join(base, r["file"]))
        x = column(data, "x")
        style = dict(marker=MARKERS[k % len(MARKERS)], ls="--", lw=0.7, ms=6, mfc="none",
                     label="%s (max err %.1e)" % (r["method"], float(r["maxErrF"])))
        ax_f.plot(x, column(data, "f"), **style)
        style["label"] = "%s (max err %.1e)" % (r["method"], float(r["maxErrG"]))
        ax_g.plot(x, column(data, "dfdx"), **style)
    ax_f.set_title("f")
    ax_g.set_title("f'")
    for ax in (ax_f, ax_g):
        ax.set_xlabel("x")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle("%s, h = %s dx, %s (%s particles)" % (dist, h_name(h), function,
                                                        rows[0].get("particles", "?")))
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def plot_maps(base, key, rows, png):
    dist, h, function = key
    n = len(rows)
    fig, axes = plt.subplots(2, n, figsize=(2.1 * n + 1.4, 5.0), squeeze=False,
                             constrained_layout=True)
    floor = 1e-16  # errors below are drawn at the floor (rounding)
    image = None
    for k, r in enumerate(rows):
        data = read_csv(os.path.join(base, r["file"]))
        x, y = column(data, "x"), column(data, "y")
        for row, (field, label) in enumerate((("errF", "errF"), ("errG", "errG"))):
            e = [math.log10(max(v, floor)) if math.isfinite(v) else 2.0 for v in column(data, field)]
            ax = axes[row][k]
            image = ax.scatter(x, y, c=e, s=14, cmap="viridis", vmin=-16, vmax=1)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            err = float(r["maxErrF" if row == 0 else "maxErrG"])
            ax.set_title("%s\n%s max %.1e" % (r["method"], label, err), fontsize=8)
    fig.colorbar(image, ax=axes, shrink=0.8, label="log10 error")
    fig.suptitle("%s, h = %s dx, %s (%s particles)" % (dist, h_name(h), function,
                                                        rows[0].get("particles", "?")))
    fig.savefig(png, dpi=100)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("-case", default=".", help="case folder (default .)")
    args = p.parse_args()
    base = os.path.join(args.case, "postProcessing", "consistencyTest")
    summary_file = os.path.join(base, "summary.csv")
    if not os.path.exists(summary_file):
        sys.exit("plotConsistency.py: %s not found: run consistencyTest first" % summary_file)
    summary = read_csv(summary_file)
    if not summary:
        sys.exit("plotConsistency.py: %s has no setups" % summary_file)
    for key, rows in setups(summary).items():
        dist, h, function = key
        png = os.path.join(args.case, "%s_h%s_%s.png" % (dist, h_name(h), function))
        if int(rows[0].get("dimension", "1")) == 1:
            plot_1d(base, key, rows, png)
        else:
            plot_maps(base, key, rows, png)
        print("wrote", png)


if __name__ == "__main__":
    main()
