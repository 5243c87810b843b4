#!/usr/bin/env python3
"""The Taylor-Green vortex's error against the exact solution, from the taylorGreenError function
object's file (tutorials/wcsphFoam/taylorGreen2D).

    taylorGreen.py DAT [--nu 0.01] [--L 1] [--plot taylorGreen.png]
                       [--maxL2 E] [--decayTolerance F] [--compare DAT2 --minOrder P --ratio R]

Prints, at the last row: the L2 velocity error, the kinetic-energy error, and the decay rate of the
kinetic energy fitted over the second half of the run against the exact 2 * 2 nu k^2 (k = 2 pi / L).
Checks (exit 1 when one fails, for the CTest tests): --maxL2 (L2 at the end at most E),
--decayTolerance (fitted decay rate within F, relative, of the exact one), --compare with a run at
R times finer dx (L2 order log(e / e2) / log(R) at least --minOrder).
"""
import argparse
import math
import sys


def read(path):
    rows = [[float(v) for v in l.split()] for l in open(path) if l.strip() and not l.startswith("#")]
    if len(rows) < 3:
        sys.exit("taylorGreen.py: %s has %d rows; the run needs at least 3 writes" % (path, len(rows)))
    return rows


def decayRate(rows):
    # Least squares slope of ln E over the second half of the run.
    t0 = rows[-1][0] / 2
    pts = [(r[0], math.log(r[2])) for r in rows if r[0] >= t0 and r[2] > 0]
    n = len(pts)
    mt = sum(t for t, _ in pts) / n
    me = sum(e for _, e in pts) / n
    return -sum((t - mt) * (e - me) for t, e in pts) / sum((t - mt) ** 2 for t, _ in pts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dat")
    ap.add_argument("--nu", type=float, default=0.01)
    ap.add_argument("--L", type=float, default=1.0)
    ap.add_argument("--plot")
    ap.add_argument("--maxL2", type=float)
    ap.add_argument("--decayTolerance", type=float)
    ap.add_argument("--compare")
    ap.add_argument("--minOrder", type=float)
    ap.add_argument("--ratio", type=float, default=2.0)
    a = ap.parse_args()
    rows = read(a.dat)
    k = 2 * math.pi / a.L
    exact = 4 * a.nu * k * k
    rate = decayRate(rows)
    last = rows[-1]
    print("t = %g: L2 velocity error %.4g, kinetic-energy error %+.4g, max-speed error %+.4g"
          % (last[0], last[1], last[4], last[5] / last[6] - 1))
    print("kinetic-energy decay rate %.5g 1/s (exact 16 pi^2 nu = %.5g): %+.3g%%" % (rate, exact, 100 * (rate / exact - 1)))
    ok = True
    if a.maxL2 is not None and not last[1] <= a.maxL2:
        print("FAIL: L2 %.4g above %.4g" % (last[1], a.maxL2))
        ok = False
    if a.decayTolerance is not None and not abs(rate / exact - 1) <= a.decayTolerance:
        print("FAIL: decay rate off by %.3g%%, more than %.3g%%" % (100 * abs(rate / exact - 1), 100 * a.decayTolerance))
        ok = False
    if a.compare:
        fine = read(a.compare)[-1]
        order = math.log(last[1] / fine[1]) / math.log(a.ratio)
        print("L2 order against %s: %.3f (%.4g -> %.4g)" % (a.compare, order, last[1], fine[1]))
        if a.minOrder is not None and not order >= a.minOrder:
            print("FAIL: order %.3f below %.3f" % (order, a.minOrder))
            ok = False
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        t = [r[0] for r in rows]
        fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
        ax[0].semilogy(t, [r[2] for r in rows], label="SPH")
        ax[0].semilogy(t, [r[3] for r in rows], "k--", label="exact")
        ax[0].set_xlabel("t (s)")
        ax[0].set_ylabel("kinetic energy (J/m)")
        ax[0].legend()
        ax[1].plot(t, [r[1] for r in rows])
        ax[1].set_xlabel("t (s)")
        ax[1].set_ylabel("L2 velocity error (relative)")
        fig.suptitle("Taylor-Green vortex, Re = %g" % (1 / a.nu * a.L))
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
