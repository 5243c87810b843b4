#!/bin/bash
# damBreakFoam -parallel under mpirun (issue #16): the paper's dam break, coarse and short (dx 0.05,
# to t = 0.6 s, the issue's surge-front time), run on one process; on 2 processes restarted at t = 0.2 s (startFrom latestTime)
# on one; on 3 processes (oversubscribed on CI's 2 cores) restarted on 2. Every function-object
# file must match the one-process run to 1e-9 (relative, row by row: the neighbour sums run in
# another order), the surge front to 0.1%, and the parallel runs' fluid.pvd must list one file a
# time (.pvtp pieces, then .vtp after a restart on one process) with every particle. A restart
# with a piece missing must name it. Last, an error on one process alone (the master cannot
# write its piece) must end every process with the error, not leave the others waiting.
# Usage: parallelRun.sh SOURCE_DIR BUILD_DIR WORK_DIR MPIEXEC
set -u
source=$1 build=$2 work=$3 mpiexec=$4
fail() { echo "parallelRun: $*"; exit 1; }
. "$source/test/copyTutorial.sh"
copyTutorial "$source" tutorials/damBreakFoam/damBreak2D "$work/case" || exit 1
set=(-set system/particleDict:dx=0.05 -set system/controlDict:writeInterval=0.05)
"$build/bin/generateParticles" "${set[@]}" > log.generateParticles 2>&1 || { cat log.generateParticles; exit 1; }
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() { # folder, processes, end time, extra arguments
    local dir=$1 np=$2 end=$3
    shift 3
    if [ "$np" = 1 ]; then
        (cd "$dir" && "$build/bin/damBreakFoam" "${set[@]}" -set system/controlDict:endTime=$end "$@")
    else
        (cd "$dir" && "$mpiexec" -np "$np" --oversubscribe "$build/bin/damBreakFoam" -parallel "${set[@]}" \
            -set system/controlDict:endTime=$end "$@")
    fi > "$dir/log.np$np" 2>&1 || { tail -n 20 "$dir/log.np$np"; fail "the run on $np processes failed"; }
}
for d in one two three; do rm -rf "$work/$d" && cp -r "$work/case" "$work/$d" || exit 1; done
# Each stops at 0.2 s and restarts (a function object that samples every n steps counts afresh).
run "$work/one" 1 0.2
run "$work/one" 1 0.6 -set system/controlDict:startFrom=latestTime
run "$work/two" 2 0.2
grep -q "on 2 processes" "$work/two/log.np2" || fail "the log does not say 'on 2 processes'"
run "$work/two" 1 0.6 -set system/controlDict:startFrom=latestTime
grep -q "restart from time 0.2" "$work/two/log.np1" || { head -n 12 "$work/two/log.np1"; fail "no restart from 0.2"; }
run "$work/three" 3 0.2
run "$work/three" 2 0.6 -set system/controlDict:startFrom=latestTime
grep -q "restart from time 0.2" "$work/three/log.np2" || { head -n 12 "$work/three/log.np2"; fail "no restart from 0.2 on 2"; }
for parallel in two three; do
python3 - "$work/one" "$work/$parallel" <<'PY' || exit 1
import glob, os, sys
one, two = sys.argv[1:]
files = sorted(glob.glob(os.path.join(one, "postProcessing", "*", "0", "*.dat")))
assert len(files) >= 4, "expected the tutorial's function-object files, found %s" % files
for f in files:
    g = f.replace(one, two, 1)
    rows = lambda p: [l.split() for l in open(p) if l.strip() and not l.startswith("#")]
    a, b = rows(f), rows(g)
    assert len(a) == len(b), "%s: %d rows on one process, %d in parallel" % (os.path.basename(f), len(a), len(b))
    worst = 0.0
    for x, y in zip(a, b):
        for u, v in zip(map(float, x), map(float, y)):
            if u == u or v == v:
                worst = max(worst, abs(u - v) / max(abs(u), abs(v), 1e-30) if abs(u - v) > 1e-12 else 0.0)
    assert worst < 1e-9, "%s differs by %.3g (relative)" % (os.path.basename(f), worst)
    print("parallelRun: %s matches (%d rows, largest relative difference %.2g)" % (os.path.basename(f), len(a), worst))
front = lambda p: [float(l.split()[1]) for l in open(p) if l.strip() and not l.startswith("#")][-1]
z1 = front(os.path.join(one, "postProcessing", "surgeFront", "0", "surgeFront.dat"))
z2 = front(os.path.join(two, "postProcessing", "surgeFront", "0", "surgeFront.dat"))
assert abs(z1 - z2) <= 1e-3 * abs(z1), "front at the end: %g on one process, %g in parallel" % (z1, z2)
PY
python3 - "$work/$parallel" "$work/one" <<'PY' || exit 1
# The series the parallel run wrote: per time a .pvtp that names the
# pieces the processes wrote, each a .vtp of the writer the serial runs use (VTK's readers open
# them in testParticleIO.cpp and test/mpi/testMpiParallelIO.cpp), with every particle once in all.
import os, re, sys
import xml.etree.ElementTree as ET
parallel, one = sys.argv[1:]
sets = ET.parse(os.path.join(parallel, "fluid.pvd")).getroot().findall(".//DataSet")
times = [float(d.get("timestep")) for d in sets]
assert len(times) == 13 and abs(times[-1] - 0.6) < 1e-9, "times in the parallel fluid.pvd: %s" % times
points = lambda path: int(re.search(rb'NumberOfPoints="(\d+)"', open(path, "rb").read(4096)).group(1))
n = points(os.path.join(one, "0.6", "fluid.vtp"))
kinds = set()
for d in sets:
    f = os.path.join(parallel, d.get("file"))
    kinds.add(os.path.splitext(f)[1])
    if f.endswith(".pvtp"):
        pieces = [p.get("Source") for p in ET.parse(f).getroot().iter("Piece")]
        got = sum(points(os.path.join(os.path.dirname(f), p)) for p in pieces)
    else:
        got = points(f)
    assert got == n, "%s: %d particles in the parallel output, %d in the serial" % (d.get("file"), got, n)
# Written on 2 or 3 processes up to 0.2 s (pieces), on 1 or 2 after the restart.
assert ".pvtp" in kinds, "no .pvtp in %s/fluid.pvd" % parallel
print("parallelRun: %s/fluid.pvd lists %d times (%s) of %d particles each" % (os.path.basename(parallel), len(times), " and ".join(sorted(kinds)), n))
PY
done

# A restart from pieces with one missing: an error naming it, on every process count.
rm -rf "$work/missing" && cp -r "$work/three" "$work/missing" && rm -f "$work/missing/0.2/fluid_1.vtp" || exit 1
(cd "$work/missing" && "$build/bin/damBreakFoam" "${set[@]}" -set system/controlDict:endTime=0.3 \
    -set system/controlDict:startFrom=startTime -set system/controlDict:startTime=0.2) > "$work/missing/log" 2>&1
[ $? = 0 ] && fail "a restart with a piece missing succeeded"
grep -q "fluid_1.vtp" "$work/missing/log" || { tail -n 20 "$work/missing/log"; fail "the error does not name the missing piece"; }
echo "parallelRun: a restart with a missing piece stops with: $(grep -m1 fluid_1.vtp "$work/missing/log")"

# An error on the master alone: its piece of the walls cannot replace a folder of that name
# (a non-empty one), the other processes' pieces are written; they must not wait for it forever
# (timeout: a hang fails the test, not CTest's limit).
rm -rf "$work/broken" && cp -r "$work/case" "$work/broken" && mkdir -p "$work/broken/0.05/wall_0.vtp/x" || exit 1
(cd "$work/broken" && timeout 60 "$mpiexec" -np 2 --oversubscribe "$build/bin/damBreakFoam" -parallel "${set[@]}" \
    -set system/controlDict:endTime=0.2) > "$work/broken/log" 2>&1
rc=$?
[ $rc = 124 ] && fail "an error on the master left the other process waiting (killed after 60 s)"
[ $rc = 0 ] && fail "the run with an unwritable time directory succeeded"
grep -q "\[process 0\] --> damBreakFoam FATAL ERROR" "$work/broken/log" && grep -q "0.05/wall_0.vtp" "$work/broken/log" \
    || { tail -n 20 "$work/broken/log"; fail "no error naming process 0 and the file it could not write"; }
echo "parallelRun: an error on the master ends the run (exit code $rc) with its message"

# A correction with per-pair weights in a conservative form: not served by the halo; an error
# naming system/sphSchemes, the entry correctedForm and the choices.
rm -rf "$work/weights" && cp -r "$work/case" "$work/weights" || exit 1
(cd "$work/weights" && timeout 60 "$mpiexec" -np 2 --oversubscribe "$build/bin/damBreakFoam" -parallel "${set[@]}" \
    -set "system/sphSchemes:correction={ type dsph; discontinuity { type plane; point (5 0); normal (1 0); } }" -set "system/sphSchemes:correctedTerms=(pressureGradient)" \
    -set system/sphSchemes:correctedForm=reverse -set system/controlDict:endTime=0.01) > "$work/weights/log" 2>&1
[ $? = 0 ] && fail "dsph with correctedForm reverse ran in parallel"
grep -q "sphSchemes" "$work/weights/log" && grep -q "'correctedForm'" "$work/weights/log" \
    && grep -q "correctedForm nonConservative" "$work/weights/log" \
    || { tail -n 20 "$work/weights/log"; fail "no error naming system/sphSchemes, correctedForm and the choices"; }
echo "parallelRun: per-pair weights in a conservative form stop with: $(grep -m1 correctedForm "$work/weights/log")"
