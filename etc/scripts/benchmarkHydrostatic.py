#!/usr/bin/env python3
"""The hydrostatic tank (tutorials/damBreakFoam/hydrostaticTank) with every scheme, to 10 s.

    benchmarkHydrostatic.py [--dx 0.02] [--c0 44.3] [--kernel wendlandC2:2] [--delta 0.025]
                            [--endTime 10] [--threads 1] [--jobs 1] [--corrections ...]
                            [--shifting none deltaPlus] [--plainBelowLambda 0]
                            [--out benchmarks/hydrostaticTank.csv] [--append] [--commit ID]

For each correction (none cspm kernelGradientCorrection fpm kgf) x correctedTerms x shifting
(none, deltaPlus), runs the tutorial in a scratch copy (the sphSchemes entries set with -set) and
records the hydrostaticError function object's max and RMS of |p - rho0 g (H - y)| / (rho0 g H)
below the free-surface band at the last row (t = endTime unless a guard stopped the run), the
largest max over the run, the kinetic energy and pressure noise at the end, the wall time,
steps, particle-steps per second, and the guard that stopped the run, if one did.
dx, c0, the kernel (type:hOverDx) and delta-SPH's delta default to the tutorial's values and are
always set, so every row of the csv says what it ran; --append adds rows to an existing csv
(e.g. a second set with the dam breaks' --kernel cubicSpline:1.3 --delta 0.1 --c0 22.1).
correctedTerms: plain SPH (none) corrects nothing, so it runs (densityGradient) only (the
correction is the identity there); every other correction runs the default (densityGradient)
and (pressureGradient divergence densityGradient) with correctedForm reverse, the form that keeps
the corrected pressure force conservative (doc/userGuide.md, the flow solvers).
--jobs runs that many cases at once, each on --threads threads (OMP_WAIT_POLICY passive); run the
script under `nice` on a shared machine. Standard library only.
"""
import argparse
import concurrent.futures
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
project = os.path.abspath(os.path.join(here, "..", ".."))
tutorial = os.path.join(project, "tutorials", "damBreakFoam", "hydrostaticTank")
sys.path.insert(0, here)
import hydrostaticError  # noqa: E402

ALL_TERMS = "(pressureGradient divergence densityGradient)"


def variants(corrections, shiftings):
    """(correction, correctedTerms, correctedForm, shifting) of every run."""
    out = []
    for corr in corrections:
        schemes = [("(densityGradient)", "nonConservative")]
        if corr != "none":
            schemes.append((ALL_TERMS, "reverse"))
        for terms, form in schemes:
            for shifting in shiftings:
                out.append((corr, terms, form, shifting))
    return out


def last_value(path, column):
    """The given column of the last row of a function object's .dat file (None if absent)."""
    if not os.path.exists(path):
        return None
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    return float(rows[-1][column]) if rows else None


def run(bindir, variant, a):
    corr, terms, form, shifting = variant
    correction = "{ type none; }" if corr == "none" else "{ type %s; maxConditionNumber 20; }" % corr
    kernel, hOverDx = a.kernel.split(":")
    sets = ["-set", "system/particleDict:dx=%g" % a.dx, "-set", "system/controlDict:endTime=%g" % a.endTime,
            "-set", "constant/physicalProperties:equationOfState/c0=%g" % a.c0,
            "-set", "system/sphSchemes:kernel={ type %s; hOverDx %s; }" % (kernel, hOverDx),
            "-set", "system/sphSchemes:densityDiffusion/delta=%g" % a.delta,
            "-set", "system/sphSchemes:correction=" + correction,
            "-set", "system/sphSchemes:correctedTerms=" + terms,
            "-set", "system/sphSchemes:correctedForm=" + form,
            "-set", "system/sphSchemes:shifting={ type %s; }" % shifting,
            "-set", "system/sphSchemes:plainBelowLambda=%g" % a.plainBelowLambda]
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads), OMP_WAIT_POLICY="passive")
    case = tempfile.mkdtemp(prefix="sphHydrostatic")
    shutil.rmtree(case)
    shutil.copytree(tutorial, case)
    try:
        subprocess.run([os.path.join(bindir, "generateParticles"), "-case", case] + sets, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        t0 = time.time()
        p = subprocess.run([os.path.join(bindir, "damBreakFoam"), "-case", case] + sets,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        wall = time.time() - t0
        log = p.stdout
        times = re.findall(r"^Time = (\S+)", log, re.M)
        reached = float(times[-1]) if times else 0.0
        progress = re.findall(r"step (\d+)\s+(\d+) particles", log)
        end = re.search(r"^End: (\d+) steps in .*?: (\S+) particle-steps/s", log, re.M)
        steps = int(end.group(1)) if end else (int(progress[-1][0]) if progress else 0)
        particles = int(progress[-1][1]) if progress else 0
        guard = ""
        if p.returncode != 0:
            g = re.search(r"Stability guard in the step from time (\S+) to \S+: ([a-z ]+)", log)
            guard = g.group(2).strip() if g else "error: " + log.strip().splitlines()[-1][:80]
            if g:
                reached = float(g.group(1))
        post = os.path.join(case, "postProcessing")
        dat = os.path.join(post, "hydrostaticError", "0", "hydrostaticError.dat")
        rows = hydrostaticError.read_rows(dat) if os.path.exists(dat) else []
        worst = hydrostaticError.worst(rows, 1, 0.0)[0] if rows else float("nan")
        kinetic = last_value(os.path.join(post, "energy", "0", "energy.dat"), 1)
        noise = last_value(os.path.join(post, "pressureNoise", "0", "pressureNoise.dat"), 2)
        return {"reached": "%.4f" % reached, "stoppedEarly": "yes" if p.returncode != 0 else "no",
                "guard": guard,
                "maxError": "%.4e" % rows[-1][1] if rows else "", "rmsError": "%.4e" % rows[-1][2] if rows else "",
                "maxErrorOverRun": "%.4e" % worst, "particlesBelowBand": rows[-1][3] if rows else "",
                "kineticEnergy": "%.4e" % kinetic if kinetic is not None else "",
                "pressureNoise": "%.4e" % noise if noise is not None else "",
                "wallTime": "%.1f" % wall, "steps": steps, "particles": particles,
                "particleStepsPerSecond": "%.4g" % (particles * steps / wall if wall > 0 else 0)}
    finally:
        shutil.rmtree(case, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--c0", type=float, default=44.3)
    ap.add_argument("--kernel", default="wendlandC2:2", help="type:hOverDx")
    ap.add_argument("--delta", type=float, default=0.025)
    ap.add_argument("--endTime", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--plainBelowLambda", type=float, default=0.0)
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "kernelGradientCorrection", "fpm", "kgf"])
    ap.add_argument("--shifting", nargs="+", default=["none", "deltaPlus"])
    ap.add_argument("--out", default=os.path.join(project, "benchmarks", "hydrostaticTank.csv"))
    ap.add_argument("--append", action="store_true", help="add rows to --out instead of replacing it")
    ap.add_argument("--commit", default="", help="the commit measured, for the csv (the script runs no git)")
    a = ap.parse_args()
    bindir = os.path.join(os.environ.get("SPH_BUILD_DIR", os.path.join(project, "build")), "bin")
    fields = ["correction", "correctedTerms", "form", "shifting", "plainBelowLambda", "kernel", "delta", "dx", "c0",
              "endTime",
              "reached", "stoppedEarly", "guard", "maxError", "rmsError", "maxErrorOverRun", "particlesBelowBand",
              "kineticEnergy", "pressureNoise", "wallTime", "threads", "steps", "particles",
              "particleStepsPerSecond", "commit", "date"]
    todo = variants(a.corrections, a.shifting)
    header = not (a.append and os.path.exists(a.out))
    with open(a.out, "a" if a.append else "w", newline="") as f, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        w = csv.DictWriter(f, fieldnames=fields)
        if header:
            w.writeheader()
        futures = [pool.submit(run, bindir, v, a) for v in todo]
        for (corr, terms, form, shifting), fut in zip(todo, futures):  # rows in a fixed order
            r = fut.result()
            r.update({"correction": corr, "correctedTerms": terms, "form": form, "shifting": shifting,
                      "plainBelowLambda": a.plainBelowLambda, "kernel": a.kernel, "delta": a.delta,
                      "dx": a.dx, "c0": a.c0, "endTime": a.endTime,
                      "threads": a.threads, "commit": a.commit, "date": time.strftime("%Y-%m-%d")})
            w.writerow(r)
            f.flush()
            print(corr, terms, form, shifting, r["reached"], r["guard"], r["maxError"], r["rmsError"],
                  r["wallTime"], flush=True)


if __name__ == "__main__":
    main()
