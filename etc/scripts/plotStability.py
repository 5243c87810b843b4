#!/usr/bin/env python3
"""Stability maps from sphStability's CSV: one panel per (kernel, dx, disorder), corrections
against CFL numbers, each cell coloured by the outcome and annotated with the time reached (and
the accuracy metric, in %, for the stable runs).

    plotStability.py postProcessing/sphStability/stability.csv [--out stability.png] [--title TEXT]
"""
import argparse
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

OUTCOMES = ["stable", "energyGrowth", "guardStop", "particleLoss", "crash"]
COLOURS = ["#4daf4a", "#ffd92f", "#ff7f00", "#984ea3", "#e41a1c"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", default=None)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit("plotStability: no runs in " + a.csv)
    order = ["none", "cspm", "kernelGradientCorrection", "fpm", "kgf"]
    corrections = sorted({r["correction"] for r in rows}, key=lambda c: (order.index(c) if c in order else 99, c))
    cfls = sorted({float(r["cfl"]) for r in rows})
    panels = sorted({(r["kernel"], float(r["dx"]), float(r["disorder"])) for r in rows})
    fig, axes = plt.subplots(1, len(panels), figsize=(1.2 + 1.25 * len(cfls) * len(panels), 0.9 + 0.55 * len(corrections)),
                             squeeze=False)
    for ax, (kernel, dx, dis) in zip(axes[0], panels):
        grid = [[0] * len(cfls) for _ in corrections]
        for r in rows:
            if (r["kernel"], float(r["dx"]), float(r["disorder"])) != (kernel, dx, dis):
                continue
            i, j = corrections.index(r["correction"]), cfls.index(float(r["cfl"]))
            grid[i][j] = OUTCOMES.index(r["outcome"]) if r["outcome"] in OUTCOMES else len(OUTCOMES) - 1
            text = "t %.3g" % float(r["timeReached"] or 0)
            if r["outcome"] == "stable" and r["accuracy"]:
                text += "\n%.1f%%" % (100 * float(r["accuracy"]))
            elif r["outcome"] != "stable":
                text += "\n" + (r["detail"] or r["outcome"])[:10]
            ax.text(j, i, text, ha="center", va="center", fontsize=7)
        ax.imshow(grid, cmap=ListedColormap(COLOURS), vmin=0, vmax=len(OUTCOMES) - 1, aspect="auto")
        ax.set_xticks(range(len(cfls)), ["%g" % c for c in cfls])
        ax.set_yticks(range(len(corrections)), corrections)
        ax.set_xlabel("CFL number")
        ax.set_title("%s, dx %g, jitter %g dx" % (kernel, dx, dis), fontsize=9)
    fig.legend(handles=[Patch(color=c, label=o) for o, c in zip(OUTCOMES, COLOURS)], loc="lower center",
               ncol=len(OUTCOMES), fontsize=8, frameon=False)
    if a.title:
        fig.suptitle(a.title, fontsize=10)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.csv)), "stability.png")
    fig.savefig(out, dpi=130)
    print("plotStability: wrote", out)


if __name__ == "__main__":
    main()
