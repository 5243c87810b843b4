#!/usr/bin/env python3
"""Work-precision plot of the corrections benchmark (sphBenchmarkCorrections).

Reads benchmarks/corrections.csv (Google Benchmark CSV, written by etc/scripts/runBenchmarks) and
writes benchmarks/workPrecision.png: the gradient error of f = sin(2 pi x) cos(2 pi y) against the
wall time of the weight computation per particle, log-log, one line per correction through its
resolutions (labelled with n, particles = n^2). Four panels: maximum and RMS error over all
particles (top) and over the particles at least 3h from the boundary (bottom). A further CSV
(e.g. a run with another OMP_NUM_THREADS) is drawn dashed in the same colours, its thread count
in the legend; the grey band marks the pair-data time (buildPairData) for scale.
Usage: plotWorkPrecision.py [CSV ...] [-o PNG]   (matplotlib with the Agg backend)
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
    sys.exit("plotWorkPrecision.py: matplotlib is missing (%s): install Debian's "
             "python3-matplotlib with etc/installDependencies" % e)

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PANELS = [("maxErrG", "max |grad error|, all particles"),
          ("rmsErrG", "RMS grad error, all particles"),
          ("maxErrGInterior", "max |grad error|, >= 3h from the boundary"),
          ("rmsErrGInterior", "RMS grad error, >= 3h from the boundary")]
MARKERS = ["o", "s", "^", "v", "D", "x", "P", "*"]
STYLES = ["-", "--", ":", "-."]


def read_benchmark_csv(path):
    """Rows of a Google Benchmark CSV as dicts: the context lines before the header skipped."""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    start = next((k for k, line in enumerate(lines) if line.startswith("name,")), None)
    if start is None:
        sys.exit("plotWorkPrecision.py: %s has no 'name,...' header: not a Google Benchmark CSV"
                 % path)
    rows = list(csv.DictReader(lines[start:]))
    for r in rows:
        if r.get("error_occurred") == "true":
            sys.exit("plotWorkPrecision.py: %s: benchmark %s failed: %s"
                     % (path, r["name"], r.get("error_message", "")))
    return rows


def number(row, key, path):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        sys.exit("plotWorkPrecision.py: %s: benchmark %s has no number '%s' (run the current "
                 "sphBenchmarkCorrections)" % (path, row.get("name"), key))


AGGREGATES = ("_mean", "_median", "_stddev", "_cv")


def series(rows, path):
    """The thread count, {method: [(resolution, nsPerParticle, {counter: value})]} and the
    pairData points (resolution, nsPerParticle).
    With --benchmark_repetitions the medians are used, else the single runs."""
    medians = any(r["name"].endswith("_median") for r in rows)
    out, pair_data, threads = {}, [], set()
    for r in rows:
        name = r["name"]
        if medians != name.endswith("_median") or (not medians and name.endswith(AGGREGATES)):
            continue
        parts = name.split("/")
        if len(parts) < 3:
            continue
        n = number(r, "resolution", path)
        t = number(r, "nsPerParticle", path)
        if parts[0] == "pairData":
            pair_data.append((n, t))
        elif parts[0] == "weights":
            errs = {k: number(r, k, path) for k, _ in PANELS}
            out.setdefault(parts[1], []).append((n, t, errs))
        threads.add(int(number(r, "threads", path)))
    if not out:
        sys.exit("plotWorkPrecision.py: %s has no weights/<method>/<n> benchmarks" % path)
    for pts in out.values():
        pts.sort()
    label = "%s thread%s" % ("/".join(str(t) for t in sorted(threads)),
                             "" if threads == {1} else "s")
    return label, out, sorted(pair_data)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("csv", nargs="*", help="benchmark CSV files (default benchmarks/corrections.csv)")
    p.add_argument("-o", dest="out", default=os.path.join(ROOT, "benchmarks", "workPrecision.png"),
                   help="output PNG (default benchmarks/workPrecision.png)")
    args = p.parse_args()
    files = args.csv or [os.path.join(ROOT, "benchmarks", "corrections.csv")]
    data = []
    for path in files:
        if not os.path.exists(path):
            sys.exit("plotWorkPrecision.py: %s not found: run etc/scripts/runBenchmarks <build> "
                     "--benchmark_filter=weights|pairData first" % path)
        data.append(series(read_benchmark_csv(path), path))

    methods = []
    for _, s, _ in data:
        methods += [m for m in s if m not in methods]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    fig, axes = plt.subplots(2, 2, figsize=(12, 9), squeeze=False)
    for ax, (key, title) in zip(axes.flat, PANELS):
        for f, (label, s, pair_data) in enumerate(data):
            style = STYLES[f % len(STYLES)]
            for m, method in enumerate(methods):
                pts = [q for q in s.get(method, []) if q[1] > 0 and q[2][key] > 0
                       and math.isfinite(q[2][key])]
                if not pts:
                    continue
                first = key == PANELS[0][0] and f == 0
                ax.loglog([q[1] for q in pts], [q[2][key] for q in pts], style,
                          marker=MARKERS[m % len(MARKERS)], color=colours[m % len(colours)],
                          label=method if first else None)
            if f == 0:
                for m, method in enumerate(methods):
                    for n, t, errs in s.get(method, []):
                        if t > 0 and errs[key] > 0 and math.isfinite(errs[key]):
                            ax.annotate("%d" % n, (t, errs[key]), fontsize=6, alpha=0.6,
                                        xytext=(3, 3), textcoords="offset points")
            if f == 0 and pair_data:
                ts = [t for _, t in pair_data if t > 0]
                if ts:
                    ax.axvspan(min(ts), max(ts), color="0.85", zorder=0,
                               label="buildPairData" if key == PANELS[0][0] else None)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("weights: wall time per particle [ns]")
        ax.set_ylabel("gradient error")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    # Line styles: one per CSV file (thread count).
    proxies = [plt.Line2D([], [], color="k", linestyle=STYLES[f % len(STYLES)], label=label)
               for f, (label, _, _) in enumerate(data)]
    axes[0][1].legend(handles=proxies, fontsize=7, loc="best")
    fig.suptitle("Corrections: work-precision, f = sin(2 pi x) cos(2 pi y), jittered 2D lattice "
                 "(20%), cubic spline, h = 1.3 dx; labels: n (n^2 particles)", fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=130)
    print("plotWorkPrecision.py: wrote %s (%d correction(s), %d file(s))"
          % (args.out, len(methods), len(data)))


if __name__ == "__main__":
    main()
