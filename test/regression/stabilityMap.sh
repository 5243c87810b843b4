#!/bin/bash
# sphStability on a small dam-break map (dx 0.05, to t = 0.15 s): CFL 0.25 runs are stable, CFL 5
# runs are stopped by a guard, every run is one CSV row with its outcome, and a map whose runs
# all fail (a broken override) still completes, recording each failure as a crash.
# Usage: stabilityMap.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -u
source=$1 build=$2 work=$3
. "$source/test/copyTutorial.sh"
copyTutorial "$source" tutorials/damBreakFoam/damBreak2D "$work" || exit 1
cat > system/stabilityDict <<DICT
FoamFile { version 2.0; format ascii; class dictionary; object stabilityDict; }
corrections (none fpm);
cfl         (0.25 5);
disorder    (0 0.2);
dx          (0.05);
endTime     0.15;
jobs        2;
accuracy    none;
DICT
"$build/bin/sphStability" > log.sphStability 2>&1 || { cat log.sphStability; exit 1; }
csv=postProcessing/sphStability/stability.csv
cat "$csv"
python3 - "$csv" <<'PY' || exit 1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 8, "expected 8 runs, got %d" % len(rows)
for r in rows:
    want = "stable" if float(r["cfl"]) == 0.25 else "guardStop"
    assert r["outcome"] == want, "%s cfl %s jitter %s: %s, expected %s" % (r["correction"], r["cfl"], r["disorder"], r["outcome"], want)
    if want == "stable":
        assert abs(float(r["timeReached"]) - 0.15) < 1e-9, r
    else:
        assert 0 < float(r["timeReached"]) < 0.15 and r["detail"], r
print("map OK")
PY
# Every run broken: the map still completes, one crash row each.
sed -i 's/^accuracy    none;/accuracy    none;\nset ("system\/sphSchemes:kernel\/hOverDx=abc");/' system/stabilityDict
"$build/bin/sphStability" > log.sphStability2 2>&1 || { cat log.sphStability2; exit 1; }
n=$(grep -c ",crash," "$csv")
[ "$n" = 8 ] || { echo "expected 8 crash rows, got $n"; cat "$csv"; exit 1; }
# The accuracy column: one run to 0.6 s (T = 3.8), its front error against frontError.py's.
cat > system/stabilityDict <<DICT
FoamFile { version 2.0; format ascii; class dictionary; object stabilityDict; }
corrections (fpm);
cfl         (0.25);
dx          (0.05);
endTime     0.6;
accuracy    surgeFront;
reference   "$source/etc/data/martinMoyce1952_front.csv";
name        accuracy;
DICT
"$build/bin/sphStability" > log.sphStability3 2>&1 || { cat log.sphStability3; exit 1; }
run=postProcessing/accuracy/runs/fpm_cubicSpline_cfl0.25_jitter0_dx0.05
python3 - postProcessing/accuracy/stability.csv "$source/etc/scripts/frontError.py" "$run" <<'PY' || exit 1
import csv, re, subprocess, sys
row = list(csv.DictReader(open(sys.argv[1])))[0]
assert row["outcome"] == "stable" and row["accuracy"], row
out = subprocess.run([sys.executable, sys.argv[2], sys.argv[3] + "/postProcessing/surgeFront/0/surgeFront.dat"],
                     capture_output=True, text=True).stdout
expected = float(re.search(r"T in \[.*\]: ([0-9.]+)%", out).group(1)) / 100
assert abs(float(row["accuracy"]) - expected) < 1e-4, (row["accuracy"], out)
print("front error", row["accuracy"], "matches frontError.py", expected)
PY
echo "stabilityMap OK"
