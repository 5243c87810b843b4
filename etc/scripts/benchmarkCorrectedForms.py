#!/usr/bin/env python3
"""Stability, accuracy and cost of every corrected scheme in the dam breaks.

    benchmarkCorrectedForms.py [--case damBreak2D | damBreakPressure2D] [--dx 0.02 ...] [--endTime 2.0]
                               [--threads 1] [--out benchmarks/correctedForms.csv] [--plainBelowLambda 0]
                               [--corrections ...] [--forms ...] [--shifting ...] [--dissipation ...]
                               [--set FILE:ENTRY=VALUE ...] [--append]

For each dx x correction x correctedForm (nonConservative adjoint reverse) x shifting (none
deltaPlus) x dissipation (deltaSPH: delta-SPH's density diffusion, delta 0.1, and Monaghan's
viscosity, alpha 0.02; riemann: the Riemann solver's pressure diffusion and limited viscosity
between fluid pairs), with correctedTerms (pressureGradient divergence densityGradient) (plain SPH:
densityGradient only; riemann: without densityGradient, which only delta-SPH reads), runs the tutorial case in a scratch folder and records the time reached
(a guard stop names the quantity), the wall time, particle-steps per second, the pressure noise
(pressureNoise function object, mean of its rows at t = 0.2, 0.4, 0.8 s that were reached) and
  damBreak2D:          the surge-front error against Martin & Moyce (1952) over T in
                       [0.4, min(3.3, reached)];
  damBreakPressure2D:  Buchner (2002)'s metrics (buchnerPressure.py): impact T error, plateau
                       mean error, probe noise.
One run at a time, on --threads threads (a shared machine: see doc/performance.md). --set passes
further -set options to every run (recorded in the column `sets`), e.g. a tank that is a whole
number of a coarser dx; --append adds rows to an existing CSV.
"""
import argparse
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
sys.path.insert(0, here)
import frontError  # noqa: E402
import buchnerPressure  # noqa: E402


DISSIPATION = {
    "deltaSPH": ("{ type deltaSPH; delta 0.1; }", "{ alpha 0.02; }"),
    "riemann": ("{ type riemann; }", "{ type riemann; walls no; }"),
}


def run(bindir, case, corr, form, shifting, dissipation, dx, end, threads, plainBelowLambda, extra):
    gradient = " densityGradient" if dissipation == "deltaSPH" else ""
    terms = "(%s)" % gradient.strip() if corr == "none" else "(pressureGradient divergence%s)" % gradient
    correction = "{ type none; }" if corr == "none" else "{ type %s; maxConditionNumber 20; }" % corr
    sets = ["-set", "system/particleDict:dx=%g" % dx, "-set", "system/controlDict:endTime=%g" % end,
            "-set", "system/controlDict:writeInterval=0.1",
            "-set", "system/sphSchemes:correction=" + correction,
            "-set", "system/sphSchemes:correctedTerms=" + terms,
            "-set", "system/sphSchemes:correctedForm=" + form,
            "-set", "system/sphSchemes:shifting={ type %s; }" % shifting,
            "-set", "system/sphSchemes:plainBelowLambda=%g" % plainBelowLambda,
            "-set", "system/sphSchemes:densityDiffusion=" + DISSIPATION[dissipation][0],
            "-set", "system/sphSchemes:artificialViscosity=" + DISSIPATION[dissipation][1]]
    for e in extra:
        sets += ["-set", e]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    subprocess.run([os.path.join(bindir, "generateParticles"), "-case", case] + sets, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    t0 = time.time()
    p = subprocess.run([os.path.join(bindir, "damBreakFoam"), "-case", case] + sets,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    wall = time.time() - t0
    log = p.stdout
    times = re.findall(r"^Time = (\S+)", log, re.M)
    reached = float(times[-1]) if times else 0.0
    steps = re.findall(r"step (\d+)\s+(\d+) particles", log)
    particleSteps = int(steps[-1][0]) * int(steps[-1][1]) if steps else 0
    guard = ""
    if p.returncode != 0:
        g = re.search(r"Stability guard in the step from time (\S+) to \S+: ([a-z ]+)", log)
        guard = g.group(2).strip() if g else "error"
        if g:
            reached = float(g.group(1))
    out = {"reached": "%.4f" % reached, "guard": guard, "wallTime": "%.1f" % wall,
           "particleStepsPerSecond": "%.4g" % (particleSteps / wall if wall > 0 else 0)}
    noise = os.path.join(case, "postProcessing", "pressureNoise", "0", "pressureNoise.dat")
    if os.path.exists(noise):
        rows = [[float(v) for v in l.split()] for l in open(noise) if l.strip() and not l.startswith("#")]
        picked = [r[2] for r in rows if any(abs(r[0] - t) < 2e-3 for t in (0.2, 0.4, 0.8))]
        out["pressureNoise"] = "%.4f" % (sum(picked) / len(picked)) if picked else ""
    dat = os.path.join(case, "postProcessing", "surgeFront", "0", "surgeFront.dat")
    if os.path.exists(dat):
        rows = frontError.read_front(dat)
        ref = frontError.read_reference(os.path.join(project, "etc", "data", "martinMoyce1952_front.csv"))
        Tmax = min(3.3, max((T for T, _ in rows), default=0.0))
        sim = [(frontError.interpolate(rows, T), Z) for T, Z in ref if 0.4 <= T <= Tmax]
        errs = [abs(z - Z) / Z for z, Z in sim if z is not None]
        if errs:
            out["frontError"] = "%.4f" % (sum(errs) / len(errs))
    probe = os.path.join(case, "postProcessing", "wallPressure", "0", "wallPressure.dat")
    if os.path.exists(probe):
        simP = buchnerPressure.read_probe(probe, 0.6, 1000.0, 9.81)
        expP = buchnerPressure.read_data(os.path.join(project, "etc", "data", "buchner2002_pressure.csv"))
        si, ei = buchnerPressure.impact(simP), buchnerPressure.impact(expP)
        sm, em = buchnerPressure.mean(simP), buchnerPressure.mean(expP)
        out.update(impactError="%.4f" % ((si - ei) / ei), meanError="%.4f" % ((sm - em) / em),
                   probeNoise="%.4f" % buchnerPressure.noise(simP))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default="damBreak2D", choices=["damBreak2D", "damBreakPressure2D"])
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02])
    ap.add_argument("--plainBelowLambda", type=float, default=0.0)
    ap.add_argument("--endTime", type=float, default=2.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(project, "benchmarks", "correctedForms.csv"))
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "kernelGradientCorrection", "fpm", "kgf"])
    ap.add_argument("--forms", nargs="+", default=["nonConservative", "adjoint", "reverse"])
    ap.add_argument("--shifting", nargs="+", default=["none", "deltaPlus"])
    ap.add_argument("--dissipation", nargs="+", default=["deltaSPH", "riemann"], choices=sorted(DISSIPATION))
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="FILE:ENTRY=VALUE")
    ap.add_argument("--append", action="store_true")
    a = ap.parse_args()
    bindir = os.path.join(os.environ.get("SPH_BUILD_DIR", os.path.join(project, "build")), "bin")
    commit = subprocess.run(["git", "-C", project, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    fields = ["case", "correction", "form", "shifting", "dissipation", "plainBelowLambda", "dx", "endTime", "threads", "reached",
              "guard", "wallTime", "particleStepsPerSecond", "pressureNoise", "frontError", "impactError",
              "meanError", "probeNoise", "sets", "commit", "date"]
    append = a.append and os.path.exists(a.out)
    with open(a.out, "a" if append else "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        if not append:
            w.writeheader()
        for dx in a.dx:
            for corr in a.corrections:
                for form in (["nonConservative"] if corr == "none" else a.forms):
                    for shifting in a.shifting:
                        for dissipation in a.dissipation:
                            case = tempfile.mkdtemp(prefix="sphForms")
                            shutil.rmtree(case)
                            shutil.copytree(os.path.join(project, "tutorials", "damBreakFoam", a.case), case)
                            r = run(bindir, case, corr, form, shifting, dissipation, dx, a.endTime, a.threads,
                                    a.plainBelowLambda, a.sets)
                            shutil.rmtree(case, ignore_errors=True)
                            r.update({"case": a.case, "correction": corr, "form": form, "shifting": shifting,
                                      "dissipation": dissipation, "plainBelowLambda": a.plainBelowLambda, "dx": dx,
                                      "endTime": a.endTime, "threads": a.threads, "commit": commit,
                                      "sets": " ".join(a.sets),
                                      "date": time.strftime("%Y-%m-%d")})
                            w.writerow(r)
                            f.flush()
                            print(dx, corr, form, shifting, dissipation, r["reached"], r["guard"],
                                  r.get("frontError", ""), r.get("impactError", ""), r.get("probeNoise", ""),
                                  r.get("pressureNoise", ""), r["wallTime"], flush=True)


if __name__ == "__main__":
    main()
