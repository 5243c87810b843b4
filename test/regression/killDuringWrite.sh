#!/bin/bash
# Faults during a run: damBreakFoam (dx 0.02, an output every 0.001 s, so kills often land in a
# write) is killed with SIGKILL at seeded random moments, restarting each time with
# startFrom latestTime. After every kill, each time directory that fluid.pvd and wall.pvd list
# must hold a complete file (well-formed XML whose appended data is all there), and no
# temporary file may be listed; a final restart must run on from the latest time.
# Usage: killDuringWrite.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -u
source=$1 build=$2 work=$3
. "$source/test/copyTutorial.sh"
copyTutorial "$source" tutorials/damBreakFoam/damBreak2D "$work" || exit 1
set_=(-set system/particleDict:dx=0.02 -set system/controlDict:writeInterval=0.001
      -set system/controlDict:endTime=1 -set system/controlDict:startFrom=latestTime)
"$build/bin/generateParticles" "${set_[@]}" > log.generateParticles 2>&1 || { cat log.generateParticles; exit 1; }
export OMP_NUM_THREADS=1
RANDOM=7
check_series()
{
    python3 - "$@" <<'PY' || exit 1
import os, sys, xml.etree.ElementTree as ET
for series in ("fluid.pvd", "wall.pvd"):
    root = ET.parse(series).getroot()  # a half-written .pvd fails here
    for ds in root.iter("DataSet"):
        f = ds.get("file")
        if f.startswith(".") or os.path.basename(f).startswith("."):
            sys.exit("%s lists a temporary file %s" % (series, f))
        data = open(f, "rb").read()
        if not data.rstrip().endswith(b"</VTKFile>"):
            sys.exit("%s lists %s, which is incomplete" % (series, f))
print("series valid:", sum(1 for _ in ET.parse("fluid.pvd").getroot().iter("DataSet")), "fluid outputs")
PY
}
for kill in 1 2 3 4 5 6; do
    "$build/bin/damBreakFoam" "${set_[@]}" > "log.run$kill" 2>&1 &
    pid=$!
    sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", 1.0 + 2.0 * r / 32767 }')"
    kill -9 $pid 2> /dev/null
    wait $pid 2> /dev/null
    echo "kill $kill: $(grep -c '^Time' "log.run$kill") log lines, latest $(ls -d [0-9]* | sort -g | tail -n 1)"
    check_series
done
latest=$(ls -d [0-9]* | sort -g | tail -n 1)
# The final restart from the latest complete output runs on to a slightly later end time.
end=$(awk -v t="$latest" 'BEGIN { printf "%.6g", t + 0.005 }')
"$build/bin/damBreakFoam" "${set_[@]}" -set system/controlDict:endTime="$end" > log.final 2>&1 || { tail -n 5 log.final; exit 1; }
grep -q "restart" log.final || { echo "the final run did not restart"; head -n 3 log.final; exit 1; }
check_series
echo "killDuringWrite OK: restarted from the latest output after 6 kills"
