#!/usr/bin/env python3
"""Square-droplet benchmark: accuracy against run time for each correction and resolution.

    benchmarkDroplet.py [--build build] [--dx 5e-5 3.3333333333e-5 2.5e-5] [--threads 2]
                        [--corrections none cspm fpm kgf] [--endTime 0.05]
                        [--out benchmarks/droplet.csv] [--plot doc/images/droplet_benchmark.png]
                        [--history doc/images/droplet_history.png] [--historyDx 2.5e-5]

For every dx and correction, tutorials/dropletSolver/squareDroplet runs (in a scratch copy,
everything else as in the tutorial) to --endTime on --threads threads. The end state is compared
with the circle of equal area (dropletCheck.py): mean curvature against 1/R, curvature spread,
(radiusMax - radiusMin)/R, pressure inside against sigma/R, kinetic energy against its peak. The
solver's "End:" line gives the run time of the time loop and the particle-steps per second. One
CSV row per (dx, correction): dx, particles, correction, threads, outcome (ok or the solver's
exit status), time (reached), steps, seconds, particleStepsPerSecond, curvatureError,
curvatureSpread, roundness, pressureError, energyRatio, and passes (all five limits of the
issue: 2%, 5%, 2%, 5%, 1%). With matplotlib, --plot draws the errors against the run time and
--history the equivalent radius, radiusMin/radiusMax and kinetic energy over time of every
correction at --historyDx.
"""
import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import dropletCheck  # noqa: E402

END = re.compile(r"End: (\d+) steps in .*?: ([0-9.e+]+) particle-steps/s")
SIGMA = 0.072
LIMITS = {"curvatureError": 0.02, "curvatureSpread": 0.05, "roundness": 0.02, "pressureError": 0.05,
          "energyRatio": 0.01}


def run_case(build, dx, corr, threads, end_time, scratch):
    case = os.path.join(scratch, f"{corr}_{dx:g}")
    shutil.copytree(os.path.join(ROOT, "tutorials", "dropletSolver", "squareDroplet"), case)
    sets = ["-set", f"system/particleDict:dx={dx!r}", "-set", f"system/controlDict:endTime={end_time}",
            "-set", "system/sphSchemes:correction={ type %s; }" % corr]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    bin_dir = os.path.join(build, "bin")
    gen = subprocess.run([os.path.join(bin_dir, "generateParticles")] + sets, cwd=case, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if gen.returncode != 0:
        sys.exit(f"benchmarkDroplet: generateParticles failed in {case}:\n{gen.stdout}")
    sol = subprocess.run([os.path.join(bin_dir, "dropletSolver")] + sets, cwd=case, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    row = {"dx": f"{dx:.6g}", "correction": corr, "threads": threads,
           "outcome": "ok" if sol.returncode == 0 else f"exit {sol.returncode}"}
    m = END.search(sol.stdout)
    data = os.path.join(case, "postProcessing", "dropletShape", "0", "dropletShape.dat")
    rows = dropletCheck.read(data) if os.path.exists(data) else []
    if rows:
        s = dropletCheck.summary(rows, SIGMA)
        row.update({"time": f"{s['time']:.6g}"})
        for key in LIMITS:
            row[key] = f"{s[key]:.5g}"
        row["passes"] = "yes" if sol.returncode == 0 and all(abs(s[k]) < v for k, v in LIMITS.items()) else "no"
    if m:
        steps, pss = int(m.group(1)), float(m.group(2))
        particles = int(round(1e-6 / dx**2))
        with open(os.path.join(case, "0", "fluid.vtp"), "rb") as f:
            found = re.search(rb'NumberOfPoints="(\d+)"', f.read(4096))
            if found:
                particles = int(found.group(1))
        row.update({"particles": particles, "steps": steps, "seconds": f"{particles * steps / pss:.2f}",
                    "particleStepsPerSecond": f"{pss:.4g}"})
    return row, rows


def plot_errors(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [("curvatureError", "mean curvature vs 1/R"), ("pressureError", "pressure inside vs sigma/R"),
            ("roundness", "(radiusMax - radiusMin) / R")]
    fig, axes = plt.subplots(1, len(keys), figsize=(5 * len(keys), 4))
    for ax, (key, title) in zip(axes, keys):
        for corr in sorted({r["correction"] for r in results}):
            pts = [(float(r["seconds"]), abs(float(r[key]))) for r in results
                   if r["correction"] == corr and r.get(key) and r.get("seconds") and r["outcome"] == "ok"]
            if pts:
                pts.sort()
                ax.loglog(*zip(*pts), "o-", label=corr)
        ax.axhline(LIMITS[key], color="grey", ls="--", lw=0.8)
        ax.set_xlabel("run time [s]")
        ax.set_ylabel("|relative error|")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_history(histories, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    peak = max(r["kineticEnergy"] for rows in histories.values() for r in rows)
    for corr, rows in histories.items():
        t = [r["time"] * 1e3 for r in rows]
        R = rows[0]["equivalentRadius"]
        line, = ax1.plot(t, [r["radiusMax"] / R for r in rows], lw=1, label=f"{corr} radiusMax")
        ax1.plot(t, [r["radiusMin"] / R for r in rows], lw=1, ls="--", color=line.get_color())
        ax2.semilogy(t[1:], [r["kineticEnergy"] for r in rows[1:]], lw=1, label=corr)
    ax1.axhline(1.0, color="k", lw=0.8)
    ax1.set_ylim(0.8, 1.3)  # an escaping particle (a failed run) would flatten the others
    ax1.set_xlabel("t [ms]")
    ax1.set_ylabel("surface radius / R (max solid, min dashed)")
    ax1.legend(fontsize=8)
    ax2.set_xlabel("t [ms]")
    ax2.set_ylabel("kinetic energy [J/m]")
    ax2.set_ylim(peak * 1e-6, peak * 3)
    ax2.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--dx", type=float, nargs="+", default=[5e-5, 1e-3 / 30, 2.5e-5])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "fpm", "kgf"])
    ap.add_argument("--endTime", type=float, default=0.05)
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "droplet.csv"))
    ap.add_argument("--plot", default=os.path.join(ROOT, "doc", "images", "droplet_benchmark.png"))
    ap.add_argument("--history", default=os.path.join(ROOT, "doc", "images", "droplet_history.png"))
    ap.add_argument("--historyDx", type=float, default=2.5e-5)
    a = ap.parse_args()
    fields = ["dx", "particles", "correction", "threads", "outcome", "time", "steps", "seconds",
              "particleStepsPerSecond"] + list(LIMITS) + ["passes"]
    results, histories = [], {}
    with tempfile.TemporaryDirectory(prefix="benchmarkDroplet.") as scratch:
        for dx in a.dx:
            for corr in a.corrections:
                row, rows = run_case(os.path.abspath(a.build), dx, corr, a.threads, a.endTime, scratch)
                results.append(row)
                if abs(dx - a.historyDx) < 1e-3 * dx and rows:
                    histories[corr] = rows
                print(", ".join(f"{k} {row.get(k, '')}" for k in fields), flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(results)
    print(f"benchmarkDroplet: wrote {a.out}")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("benchmarkDroplet: no matplotlib, no plots")
        return 0
    if a.plot:
        plot_errors(results, a.plot)
        print(f"benchmarkDroplet: wrote {a.plot}")
    if a.history and histories:
        plot_history(histories, a.history)
        print(f"benchmarkDroplet: wrote {a.history}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
