#!/usr/bin/env python3
"""Plot benchmarks/scaling.csv (benchmarkScaling.py): speed and memory against particle count.

    plotScaling.py [--csv benchmarks/scaling.csv] [--out doc/images/scaling.png] [--threads 2]
                   [--commit abc1234]

Left: fluid particle-steps per second against all particles (fluid + wall), one line per
dimension and correction, at --threads threads (the median over repeats). Right: peak bytes per
particle (all particles) against the same axis. Only the rows of --commit (default: the last
row's; the CSV keeps earlier commits' rows as history). Needs matplotlib.
"""
import argparse
import collections
import csv
import os
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", default=os.path.join(ROOT, "benchmarks", "scaling.csv"))
    ap.add_argument("--commit", default=None, help="the rows of this commit (default: the last row's)")
    ap.add_argument("--out", default=os.path.join(ROOT, "doc", "images", "scaling.png"))
    ap.add_argument("--threads", default="2")
    a = ap.parse_args()
    speed = collections.defaultdict(list)
    memory = collections.defaultdict(list)
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    commit = a.commit or rows[-1]["commit"]
    for r in rows:
        if r["commit"] == commit:
            n = int(r["fluidParticles"]) + int(r["wallParticles"])
            key = (int(r["dim"]), r["correction"])
            memory[key, n].append(float(r["bytesPerParticle"]))
            if r["threads"] == a.threads:
                speed[key, n].append(float(r["fluidParticleStepsPerSecond"]))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for data, axis in ((speed, ax), (memory, bx)):
        lines = collections.defaultdict(list)
        for (key, n), values in data.items():
            lines[key].append((n, statistics.median(values)))
        for (dim, corr), points in sorted(lines.items()):
            points.sort()
            colour = {"none": "C0", "fpm": "C1", "kgf": "C2"}.get(corr)
            axis.plot([p[0] for p in points], [p[1] for p in points], "o-" if dim == 3 else "s--",
                      color=colour, label="%dD %s" % (dim, corr))
        axis.set_xscale("log")
        axis.set_xlabel("particles (fluid + wall)")
        axis.grid(alpha=0.3, which="both")
    ax.set_yscale("log")
    ax.set_ylabel("fluid particle-steps / s (%s threads)" % a.threads)
    bx.set_ylabel("peak bytes / particle")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
