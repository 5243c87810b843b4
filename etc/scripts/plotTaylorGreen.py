#!/usr/bin/env python3
"""Work-precision plot of the Taylor-Green survey: L2 velocity error at the end time against
wall time, one line per scheme through its resolutions (runs with shifting, reverse form for
the matrix corrections, every run that reached the end).

    plotTaylorGreen.py [--csv benchmarks/taylorGreen.csv] [--out doc/images/taylorGreenWorkPrecision.png]
"""
import argparse
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
project = os.path.abspath(os.path.join(here, "..", ".."))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", default=os.path.join(project, "benchmarks", "taylorGreen.csv"))
    ap.add_argument("--out", default=os.path.join(project, "doc", "images", "taylorGreenWorkPrecision.png"))
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    lines = {}
    for r in csv.DictReader(open(a.csv)):
        if r["guard"] or r["shifting"] != "deltaPlus" or r["c0"] != "10.0" or r["form"] not in ("-", "reverse"):
            continue
        label = r["correction"] if r["correction"] != "none" else "plain SPH (%s viscosity)" % (
            "Morris" if r.get("viscosity") == "plain" else "renormalised")
        lines.setdefault(label, []).append((float(r["wallTime"]), float(r["L2"]), int(r["n"])))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for label, pts in sorted(lines.items()):
        pts.sort(key=lambda p: p[2])
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-" if "plain" not in label else "s--", label=label)
        for t, e, n in pts:
            ax.annotate("1/%d" % n, (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("wall time to t = 1 (s, 2 threads, shared machine)")
    ax.set_ylabel("L2 velocity error at t = 1")
    ax.set_title("Taylor-Green vortex, Re 100: error against cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
