#!/usr/bin/env python3
"""Weak-scaling estimate of a -parallel run's halo (issue #16): what fraction of a process's
particles are halo copies, and how many messages a step takes, for N particles per process.

    haloEstimate.py [--support 2] [--h-over-dx 1.3] [--halo-skin 1] [--log LOG ...]

Model: a process owns a cube (square in 2D) of n = N^(1/D) particle spacings a side, inside a
large domain (every side has a neighbour); its halo is every particle within the halo width w of
its box: one kernel radius + 0.5 dx (the step's drift) + the halo skin, in spacings
w = support hOverDx + 0.5 + haloSkin hOverDx (sph/parallel/DistributedSystem.hpp; --radii 3 gives
the three-radius halo of commits before 2d0a497, for comparison). The halo is
then (n + 2w)^D - n^D particles, a fraction (1 + 2w/n)^D - 1 of the owned ones. A process trades
with its 3^D - 1 neighbours (8 in 2D, 26 in 3D).

With --log, the measured halos of damBreakFoam -parallel logs ("process r: F fluid + W wall
particles, halo H + HW") are printed beside the model's count for one cut of length L spacings
(w L particles), with L given as --cut-length.
Standard library only.
"""
import argparse
import re


def width(support, h_over_dx, halo_skin, radii=1.0):
    return radii * support * h_over_dx + 0.5 + halo_skin * h_over_dx


def fraction(n_per_rank, dim, w):
    side = n_per_rank ** (1.0 / dim)
    return (1.0 + 2.0 * w / side) ** dim - 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--support", type=float, default=2.0, help="kernel support radius in h (cubic spline: 2)")
    ap.add_argument("--h-over-dx", type=float, default=1.3)
    ap.add_argument("--halo-skin", type=float, default=1.0, help="decomposeParDict haloSkin, in h")
    ap.add_argument("--radii", type=float, default=1.0, help="kernel radii in the halo width")
    ap.add_argument("--log", nargs="*", default=[], help="damBreakFoam -parallel logs to compare")
    ap.add_argument("--cut-length", type=float, nargs="*", default=[],
                    help="length of the cut between the subdomains, in spacings, one per log")
    a = ap.parse_args()
    w = width(a.support, a.h_over_dx, a.halo_skin, a.radii)
    print("halo width w = %.2f spacings" % w)
    print("dim,particlesPerProcess,haloFraction,neighbourProcesses")
    for dim in (2, 3):
        for n in (1e4, 1e6, 1e8):
            print("%d,%.0e,%.4f,%d" % (dim, n, fraction(n, dim, w), 3 ** dim - 1))
    for k, log in enumerate(a.log):
        text = open(log).read()
        rows = re.findall(r"process (\d+): (\d+) fluid \+ (\d+) wall particles, halo (\d+) \+ (\d+)", text)
        for r, f, wl, hf, hw in rows:
            owned, halo = int(f) + int(wl), int(hf) + int(hw)
            line = "%s process %s: %d owned, %d halo (%.1f%%)" % (log, r, owned, halo, 100.0 * halo / owned)
            if k < len(a.cut_length):
                line += "; model for one cut of %.0f spacings: %.0f" % (a.cut_length[k], w * a.cut_length[k])
            print(line)


if __name__ == "__main__":
    main()
