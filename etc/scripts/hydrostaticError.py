#!/usr/bin/env python3
"""The pressure of a column at rest against rho0 g (H - y), from a hydrostaticError file.

    hydrostaticError.py HYDROSTATICERROR.dat [--endTime T] [--max E] [--max-rms E] [--from T0]
                        [--plot FILE.png]

HYDROSTATICERROR.dat is the hydrostaticError function object's file (columns time maxError
rmsError particles: the max and the RMS of |p - p0 - rho0 g (H - y)| / (rho0 g H) over the fluid
below the free-surface band). Prints the errors of the last row and the largest of each over
the rows at t >= --from (default 0).
Checks, each making the exit status 1 when it fails:
  --endTime T   the run reached T (the last row is at T, up to 1e-6 T): a guard stop fails;
  --max E       maxError <= E in every row at t >= --from (and no row without particles);
  --max-rms E   the same for rmsError.
Standard library (matplotlib only for --plot).
"""
import argparse
import math
import sys


def read_rows(path):
    """(time, maxError, rmsError, particles) of every row."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, emax, erms, n = (float(v) for v in line.split()[:4])
            rows.append((t, emax, erms, int(n)))
    return rows


def worst(rows, column, t0):
    """The largest value of a column at t >= t0, NaN counting as the largest (no particle, or a
    NaN pressure); (value, time)."""
    picked = [(r[column], r[0]) for r in rows if r[0] >= t0]
    if not picked:
        return float("nan"), float("nan")
    bad = [p for p in picked if math.isnan(p[0])]
    return bad[0] if bad else max(picked)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t, [100 * r[1] for r in rows], label="max")
    ax.plot(t, [100 * r[2] for r in rows], label="RMS")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="1%")
    finite = [r[1] for r in rows if not math.isnan(r[1])]
    ax.set_ylim(0, 1.2 * max(finite + [0.01]) * 100)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|p - rho0 g (H - y)| / (rho0 g H)  (%)")
    ax.set_title("below the free-surface band (%d particles at the end)" % rows[-1][3])
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dat")
    ap.add_argument("--endTime", type=float, default=None)
    ap.add_argument("--max", type=float, default=None)
    ap.add_argument("--max-rms", type=float, default=None)
    ap.add_argument("--from", dest="t0", type=float, default=0.0)
    ap.add_argument("--plot", default=None)
    a = ap.parse_args()
    rows = read_rows(a.dat)
    if not rows:
        print("hydrostaticError: no rows in " + a.dat)
        return 1
    t, emax, erms, n = rows[-1]
    wmax, tmax = worst(rows, 1, a.t0)
    wrms, trms = worst(rows, 2, a.t0)
    print("at t = %g s (%d particles below the band): max %.4e, RMS %.4e of rho0 g H" % (t, n, emax, erms))
    print("largest at t >= %g s: max %.4e (t = %g s), RMS %.4e (t = %g s)" % (a.t0, wmax, tmax, wrms, trms))
    if a.plot:
        plot(rows, a.plot)
    failed = False
    if a.endTime is not None and not t >= a.endTime * (1 - 1e-6):
        print("FAIL: the run stopped at t = %g s, before endTime %g s" % (t, a.endTime))
        failed = True
    for name, value, at, limit in (("max", wmax, tmax, a.max), ("RMS", wrms, trms, a.max_rms)):
        if limit is None:
            continue
        if not value <= limit:  # NaN fails too
            print("FAIL: %s error %.4e at t = %g s is above the limit %.4e" % (name, value, at, limit))
            failed = True
        else:
            print("ok: %s error %.4e <= %.4e" % (name, value, limit))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
