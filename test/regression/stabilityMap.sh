#!/bin/bash
# sphStability on a small dam-break map (dx 0.05, to t = 0.15 s): CFL 0.25 runs are stable, CFL 5
# runs are stopped by a guard, every run is one CSV row with its outcome, and a map whose runs
# all fail (a broken override) still completes, recording each failure as a crash.
# Usage: stabilityMap.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -u
source=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cp -r "$source/tutorials/damBreakFoam/damBreak2D/." "$work/" && cd "$work" || exit 1
SPH_PROJECT_DIR=$source ./Allclean > /dev/null 2>&1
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
echo "stabilityMap OK"
