#!/usr/bin/env python3
"""Error against run time of the corrected schemes, from benchmarkCorrectedForms.py's CSVs.

    plotCorrectedForms.py CSV [CSV ...] --out FILE.png

One panel per CSV and dx: wall time on the x axis; the case's accuracy metric (damBreak2D: the surge
front error; damBreakPressure2D: |impact T error| and the probe noise) on the y axis, one marker
per scheme that reached the end time (the others are printed with the time reached).
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(r):
    s = r["correction"] if r["correction"] == "none" else "%s %s" % (r["correction"], r["form"])
    s += " + shift" if r["shifting"] != "none" else ""
    return s + (", " + r["dissipation"] if r.get("dissipation") else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    panels = []
    for path in a.csv:
        rows = list(csv.DictReader(open(path)))
        for dx in sorted({r["dx"] for r in rows}, key=float, reverse=True):
            panels.append((path, [r for r in rows if r["dx"] == dx]))
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.2), squeeze=False)
    for ax, (path, rows) in zip(axes[0], panels):
        case = rows[0].get("case", "damBreak2D") or "damBreak2D"
        colours = plt.get_cmap("tab20").colors
        for k, r in enumerate(r for r in rows if abs(float(r["reached"]) - float(r["endTime"])) < 1e-3):
            t, c = float(r["wallTime"]), colours[(2 * k) % 20]
            if case == "damBreakPressure2D":
                # One colour a scheme: o the impact's |T error|, x the probe noise.
                ax.plot(t, abs(float(r["impactError"])), "o", color=c, label=label(r))
                ax.plot(t, float(r["probeNoise"]), "x", color=c, ms=8)
            else:
                ax.plot(t, float(r["frontError"]), "o", color=c, label=label(r))
        stopped = ["%s: %.2f s" % (label(r), float(r["reached"])) for r in rows
                   if abs(float(r["reached"]) - float(r["endTime"])) >= 1e-3]
        ax.set_xlabel("wall time (s, %s thread)" % rows[0]["threads"])
        ax.set_ylabel("relative error / noise")
        ax.set_yscale("log")
        what = ": o |impact error|, x noise" if case == "damBreakPressure2D" else ""
        ax.set_title("%s, dx %s, to %s s%s" % (case, rows[0]["dx"], rows[0]["endTime"], what))
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        if stopped:
            print("%s: guard stops: %s" % (path, "; ".join(stopped)))
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
