#!/usr/bin/env python3
"""Dam-break validation plots: surge front Z(T) and residual column height H(tau) of one or more
runs against Martin & Moyce (1952), n^2 = 2.

    plotDamBreak.py --run LABEL CASE [--run LABEL CASE ...] [--out damBreakValidation.png]

CASE is a damBreakFoam case folder with the surgeFront and columnHeight function objects
(postProcessing/<name>/0/<name>.dat). Needs Debian's python3-matplotlib (Agg backend).
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")


def read_dat(path, cols):
    out = [[] for _ in cols]
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            for o, c in zip(out, cols):
                o.append(float(v[c]))
    return out


def read_csv(name, x, y):
    with open(os.path.join(DATA, name)) as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
    return [float(r[x]) for r in rows], [float(r[y]) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", nargs=2, action="append", metavar=("LABEL", "CASE"), required=True)
    ap.add_argument("--out", default="damBreakValidation.png")
    a = ap.parse_args()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    T, Z = read_csv("martinMoyce1952_front.csv", "T", "Z")
    ax1.plot(T, Z, "ko", label="Martin & Moyce (1952)")
    with open(os.path.join(DATA, "martinMoyce1952_height.csv")) as f:
        header = [l for l in f if not l.startswith("#")][0].strip().split(",")
    tau, H = read_csv("martinMoyce1952_height.csv", header[0], header[1])
    ax2.plot(tau, H, "ko", label="Martin & Moyce (1952)")
    for label, case in a.run:
        pp = os.path.join(case, "postProcessing")
        _, _, t1, z1 = read_dat(os.path.join(pp, "surgeFront", "0", "surgeFront.dat"), [0, 1, 2, 3])
        ax1.plot(t1, z1, "-", label=label)
        _, _, t2, h2 = read_dat(os.path.join(pp, "columnHeight", "0", "columnHeight.dat"), [0, 1, 2, 3])
        ax2.plot(t2, h2, "-", label=label)
    ax1.set_xlabel("T = t sqrt(2g/L)")
    ax1.set_ylabel("Z = x_front / L")
    ax1.set_xlim(0, 3.5)
    ax1.set_ylim(1, 4.5)
    ax1.set_title("surge front")
    ax2.set_xlabel("tau = t sqrt(g/L)")
    ax2.set_ylabel("H = height / (2L)")
    ax2.set_xlim(0, 3.0)
    ax2.set_title("residual column height")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
