#!/usr/bin/env python3
"""Regression check of the seed paper's 1D consistency tests (methods.md §3).

Runs consistencyTest on a fresh copy of tutorials/consistencyTest/discontinuous1D (or checks an
existing summary with --summary) and asserts what the paper and methods.md promise:
  - the 8 setups (uniform|nonUniform x hFactor 1|1.2 x piecewiseConstant|piecewiseLinear) are
    there, each with the 7 methods none cspm fpm kgf dsph dfpm kgfDsph;
  - dfpm and kgfDsph reproduce f and f' to rounding: maxErrF, maxErrG < 1e-12 everywhere;
  - dsph reproduces the piecewise-constant field (f and f') to rounding;
  - traditional SPH is not even C0 at the boundary: none's maxErrF >= 1/3 on
    uniform/h1/piecewiseConstant (the last particle, f = 2, misses 1/6 of its kernel);
  - the non-cut fpm and kgf are exact (1e-12) at every particle whose support does not reach the
    jump (|x - 0.5| >= 2h), boundaries included, and wrong (> 1e-3) next to it;
  - no fallbacks.
Usage: checkConsistency1D.py --app BIN --case TUTORIAL --work DIR | --summary FILE
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys

METHODS = ["none", "cspm", "fpm", "kgf", "dsph", "dfpm", "kgfDsph"]
SETUPS = [(d, h, f) for d in ("uniform", "nonUniform") for h in (1.0, 1.2)
          for f in ("piecewiseConstant", "piecewiseLinear")]
TINY = 1e-12
JUMP = 0.5


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--app", help="the consistencyTest executable")
    p.add_argument("--case", help="the tutorial case to copy")
    p.add_argument("--work", help="folder for the copy (removed first)")
    p.add_argument("--summary", help="check this summary.csv instead of running")
    a = p.parse_args()

    if a.summary:
        summary_file = a.summary
    else:
        if not (a.app and a.case and a.work):
            p.error("give --app, --case and --work, or --summary")
        shutil.rmtree(a.work, ignore_errors=True)
        shutil.copytree(os.path.join(a.case, "system"), os.path.join(a.work, "system"))
        run = subprocess.run([a.app, "-case", a.work], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, universal_newlines=True)
        print(run.stdout)
        if run.returncode != 0:
            sys.exit("checkConsistency1D: consistencyTest failed (exit %d)" % run.returncode)
        summary_file = os.path.join(a.work, "postProcessing", "consistencyTest", "summary.csv")
    base = os.path.dirname(summary_file)
    rows = read(summary_file)

    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            failures.append(what)

    index = {}
    for r in rows:
        index[(r["distribution"], float(r["hFactor"]), r["function"], r["method"])] = r
    check(len(rows) == len(SETUPS) * len(METHODS),
          "%d rows = 8 setups x 7 methods (got %d)" % (len(SETUPS) * len(METHODS), len(rows)))

    for d, h, f in SETUPS:
        name = "%s/h%g/%s" % (d, h, f)
        missing = [m for m in METHODS if (d, h, f, m) not in index]
        check(not missing,
              "%s has every method%s" % (name, " (missing %s)" % missing if missing else ""))
        if missing:
            continue
        row = {m: index[(d, h, f, m)] for m in METHODS}
        for m in ("dfpm", "kgfDsph") + (("dsph",) if f == "piecewiseConstant" else ()):
            eF, eG = float(row[m]["maxErrF"]), float(row[m]["maxErrG"])
            check(eF < TINY and eG < TINY,
                  "%s %s exact: maxErrF %.3g, maxErrG %.3g < %g" % (name, m, eF, eG, TINY))
        for m in METHODS:
            check(int(row[m]["fallbacks"]) == 0, "%s %s without fallbacks" % (name, m))
        for m in ("fpm", "kgf"):
            particles = read(os.path.join(base, row[m]["file"]))
            far = [q for q in particles if abs(float(q["x"]) - JUMP) >= 2.0 * float(q["h"])]
            near = [q for q in particles if abs(float(q["x"]) - JUMP) < 2.0 * float(q["h"])]
            worstFar = max(max(float(q["errF"]), float(q["errG"])) for q in far)
            worstNear = max(max(float(q["errF"]), float(q["errG"])) for q in near)
            check(far and worstFar < TINY,
                  "%s %s exact away from the jump (%d particles, worst %.3g)"
                  % (name, m, len(far), worstFar))
            check(worstNear > 1e-3, "%s %s errs next to the jump (worst %.3g)" % (name, m, worstNear))

    key = ("uniform", 1.0, "piecewiseConstant", "none")
    if key in index:
        e = float(index[key]["maxErrF"])
        check(e >= 1.0 / 3.0 - 1e-9, "uniform/h1/piecewiseConstant none maxErrF %.6g >= 1/3" % e)
        e = float(index[key]["maxErrG"])
        check(e > 1.0, "uniform/h1/piecewiseConstant none maxErrG %.6g = O(1/h)" % e)

    if failures:
        sys.exit("checkConsistency1D: %d check(s) failed" % len(failures))
    print("checkConsistency1D: all checks passed")


if __name__ == "__main__":
    main()
