#!/usr/bin/env python3
"""Compares the end of a droplet run with the circle of equal area (methods-reference §4.6).

Reads postProcessing/dropletShape/0/dropletShape.dat (columns time kineticEnergy meanCurvature
curvatureStd pressureInside radiusMin radiusMax equivalentRadius) and prints, for the last row,
the errors against R = equivalentRadius of the first row (the initial area, sqrt(A/pi)):
meanCurvature vs 1/R, curvatureStd / meanCurvature, (radiusMax - radiusMin) / R,
pressureInside vs sigma/R, and the kinetic energy against its peak. Each --max-* option turns
a line into a check; the exit status is 1 if any check fails. Standard library only.

  dropletCheck.py FILE --sigma 0.072 [--max-curvature-error 0.02] [--max-curvature-spread 0.05]
                  [--max-roundness 0.02] [--max-pressure-error 0.05] [--max-energy-ratio 0.01]
                  [--rounds] [--max-radius-ratio 1.5] [--csv]
--rounds requires radiusMax - radiusMin to have fallen below half its initial value;
--max-radius-ratio bounds radiusMax / R over the whole run (no particle escapes).
"""
import argparse
import math
import sys


def read(path):
    rows = []
    with open(path) as f:
        header = None
        for line in f:
            if line.startswith("#"):
                header = line[1:].split()
                continue
            if line.strip():
                rows.append(dict(zip(header, map(float, line.split()))))
    if not rows:
        sys.exit(f"dropletCheck: {path} has no rows")
    return rows


def summary(rows, sigma):
    """The end-state quantities and their errors against theory."""
    R = rows[0]["equivalentRadius"]
    last = rows[-1]
    peak = max(r["kineticEnergy"] for r in rows)
    return {
        "time": last["time"],
        "R": R,
        "meanCurvature": last["meanCurvature"],
        "curvatureError": last["meanCurvature"] * R - 1.0,
        "curvatureSpread": last["curvatureStd"] / last["meanCurvature"],
        "roundness": (last["radiusMax"] - last["radiusMin"]) / R,
        "initialRoundness": (rows[0]["radiusMax"] - rows[0]["radiusMin"]) / R,
        "pressureInside": last["pressureInside"],
        "pressureError": last["pressureInside"] / (sigma / R) - 1.0,
        "energyRatio": last["kineticEnergy"] / peak if peak > 0 else 0.0,
        "maxRadiusRatio": max(r["radiusMax"] for r in rows) / R,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--sigma", type=float, required=True)
    ap.add_argument("--max-curvature-error", type=float)
    ap.add_argument("--max-curvature-spread", type=float)
    ap.add_argument("--max-roundness", type=float)
    ap.add_argument("--max-pressure-error", type=float)
    ap.add_argument("--max-energy-ratio", type=float)
    ap.add_argument("--max-radius-ratio", type=float)
    ap.add_argument("--rounds", action="store_true")
    a = ap.parse_args()
    s = summary(read(a.file), a.sigma)
    R = s["R"]
    failed = []

    def line(text, value, limit, ok):
        verdict = "" if limit is None else ("  ok" if ok else f"  FAILED (limit {limit})")
        print(f"{text:<44} {value}{verdict}")
        if limit is not None and not ok:
            failed.append(text)

    print(f"dropletCheck: {a.file} at t = {s['time']:g} s, R = sqrt(A/pi) = {R * 1e3:.6g} mm")
    line(f"meanCurvature (1/R = {1 / R:.6g} 1/m)", f"{s['meanCurvature']:.6g} ({100 * s['curvatureError']:+.2f}%)",
         a.max_curvature_error, a.max_curvature_error is None or abs(s["curvatureError"]) < a.max_curvature_error)
    line("curvatureStd / meanCurvature", f"{100 * s['curvatureSpread']:.2f}%",
         a.max_curvature_spread, a.max_curvature_spread is None or s["curvatureSpread"] < a.max_curvature_spread)
    line("(radiusMax - radiusMin) / R", f"{100 * s['roundness']:.2f}% (start {100 * s['initialRoundness']:.2f}%)",
         a.max_roundness, a.max_roundness is None or s["roundness"] < a.max_roundness)
    line(f"pressureInside (sigma/R = {a.sigma / R:.6g} Pa)", f"{s['pressureInside']:.6g} ({100 * s['pressureError']:+.2f}%)",
         a.max_pressure_error, a.max_pressure_error is None or abs(s["pressureError"]) < a.max_pressure_error)
    line("kinetic energy / its peak", f"{100 * s['energyRatio']:.3g}%",
         a.max_energy_ratio, a.max_energy_ratio is None or s["energyRatio"] < a.max_energy_ratio)
    line("largest radiusMax / R", f"{s['maxRadiusRatio']:.4g}",
         a.max_radius_ratio, a.max_radius_ratio is None or s["maxRadiusRatio"] < a.max_radius_ratio)
    if a.rounds:
        line("radiusMax - radiusMin fell below half its start", "", "1/2", s["roundness"] < 0.5 * s["initialRoundness"])
    if failed:
        print("dropletCheck: FAILED: " + "; ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
