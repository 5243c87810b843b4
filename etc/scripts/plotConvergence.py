#!/usr/bin/env python3
"""Convergence plot of a consistencyTest run.

Reads <case>/postProcessing/consistencyTest/convergence.csv and writes <case>/convergence.png:
one column per distribution, the maximum (top) and root-mean-square (bottom) gradient error of
every method against the spacing dx, log-log, with first- and second-order reference slopes;
the legend gives each method's least-squares order.
Usage: plotConvergence.py [-case DIR]   (matplotlib with the Agg backend: no display needed)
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
    sys.exit("plotConvergence.py: matplotlib is missing (%s): install Debian's python3-matplotlib "
             "with etc/installDependencies" % e)

MARKERS = ["o", "s", "^", "v", "D", "x", "+", "*"]


def fitted_order(dx, err):
    """Least-squares slope of log(err) over log(dx), as consistencyTest prints it."""
    pts = [(math.log(x), math.log(e)) for x, e in zip(dx, err) if e > 0 and math.isfinite(e)]
    if len(pts) < 2:
        return float("nan")
    n = len(pts)
    sx = sum(p[0] for p in pts)
    sy = sum(p[1] for p in pts)
    sxx = sum(p[0] ** 2 for p in pts)
    sxy = sum(p[0] * p[1] for p in pts)
    return (n * sxy - sx * sy) / (n * sxx - sx * sx)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("-case", default=".", help="case folder (default .)")
    args = p.parse_args()
    path = os.path.join(args.case, "postProcessing", "consistencyTest", "convergence.csv")
    if not os.path.exists(path):
        sys.exit("plotConvergence.py: %s not found: run consistencyTest with a convergence study"
                 % path)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("plotConvergence.py: %s is empty" % path)
    dists, methods = [], []
    for r in rows:
        if r["distribution"] not in dists:
            dists.append(r["distribution"])
        if r["method"] not in methods:
            methods.append(r["method"])

    fig, axes = plt.subplots(2, len(dists), figsize=(5.5 * len(dists), 8), squeeze=False)
    for c, d in enumerate(dists):
        for row, (key, label) in enumerate((("maxErrG", "max |grad f error|"),
                                            ("l2ErrG", "RMS |grad f error|"))):
            ax = axes[row][c]
            for k, m in enumerate(methods):
                mine = [r for r in rows if r["distribution"] == d and r["method"] == m]
                if not mine:
                    continue
                dx = [float(r["dx"]) for r in mine]
                err = [float(r[key]) for r in mine]
                ax.loglog(dx, err, marker=MARKERS[k % len(MARKERS)], mfc="none",
                          label="%s (order %.2f)" % (m, fitted_order(dx, err)))
            # Reference slopes from the smallest error at the finest spacing.
            dx = sorted({float(r["dx"]) for r in rows if r["distribution"] == d})
            ref = [v for v in (float(r[key]) for r in rows if r["distribution"] == d) if v > 0]
            if dx and ref:
                y0 = min(ref)
                for order, style in ((1, "k:"), (2, "k--")):
                    ax.loglog(dx, [y0 * (x / dx[0]) ** order for x in dx], style, lw=0.8,
                              label="order %d" % order)
            ax.set_xlabel("dx")
            ax.set_ylabel(label)
            ax.set_title(d)
            ax.grid(True, which="both", lw=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Gradient convergence (%s)" % os.path.basename(os.path.abspath(args.case)))
    fig.tight_layout()
    png = os.path.join(args.case, "convergence.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print("wrote", png)


if __name__ == "__main__":
    main()
