#!/usr/bin/env python3
"""Mean relative error of a dam-break surge front against Martin & Moyce (1952).

    frontError.py SURGEFRONT.dat [--data etc/data/martinMoyce1952_front.csv] [--tmin 0.4] [--tmax 3.3]
                  [--max ERROR]

Metric (issue: damBreakFoam validation): mean over the Martin & Moyce points T_k in [tmin, tmax]
of |Z_sim(T_k) - Z_k| / Z_k, with Z_sim linearly interpolated in T from the surgeFront function
object (columns time xFront T Z). Prints the error; with --max, exits 1 if it is larger, or if the
run does not reach tmax. Standard library only.
"""
import argparse
import csv
import os
import sys


def read_front(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, x, T, Z = (float(v) for v in line.split()[:4])
            if Z == Z:  # drop NaN rows (no front found)
                rows.append((T, Z))
    return rows


def read_reference(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    return [(float(r["T"]), float(r["Z"])) for r in csv.DictReader(lines)]


def interpolate(rows, T):
    for (T0, Z0), (T1, Z1) in zip(rows, rows[1:]):
        if T0 <= T <= T1:
            return Z0 + (Z1 - Z0) * (T - T0) / (T1 - T0) if T1 > T0 else Z0
    return None


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("front")
    p.add_argument("--data", default=os.path.join(here, "..", "data", "martinMoyce1952_front.csv"))
    p.add_argument("--tmin", type=float, default=0.4)
    p.add_argument("--tmax", type=float, default=3.3)
    p.add_argument("--max", type=float, default=None)
    a = p.parse_args()
    sim = read_front(a.front)
    ref = [(T, Z) for T, Z in read_reference(a.data) if a.tmin <= T <= a.tmax]
    errors = []
    for T, Z in ref:
        z = interpolate(sim, T)
        if z is None:
            print(f"frontError: the run does not reach T = {T} (last T = {sim[-1][0] if sim else 0:.3f})")
            return 1
        errors.append(abs(z - Z) / Z)
        print(f"T {T:5.2f}  Z_MM {Z:5.2f}  Z_sim {z:6.3f}  error {100 * errors[-1]:5.1f}%")
    mean = sum(errors) / len(errors)
    print(f"mean relative front error over {len(errors)} points, T in [{a.tmin}, {a.tmax}]: {100 * mean:.2f}%")
    if a.max is not None and mean > a.max:
        print(f"frontError: {100 * mean:.2f}% exceeds the limit {100 * a.max:.1f}%")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
