#!/bin/bash
# A dam break made to blow up (CFL 5) must stop with the guard's message and a non-zero exit,
# leaving the last good state in a time directory that fluid.pvd lists.
# Usage: guardStop.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -u
source=$1 build=$2 work=$3
. "$source/test/copyTutorial.sh"
copyTutorial "$source" tutorials/damBreakFoam/damBreak2D "$work" || exit 1
"$build/bin/generateParticles" -set system/particleDict:dx=0.02 > log.generateParticles 2>&1 || { cat log.generateParticles; exit 1; }
# Which guard fires first (density band, domain, NaN) depends on round-off in the blow-up: any
# of them will do, as long as the message names the particle and the last good state.
"$source/test/expectError.sh" "Stability guard in the step from time .* particle [0-9]+ at .*The last good state \(time [0-9.e-]+\) is in [0-9.e-]+/" \
    "$build/bin/damBreakFoam" -set system/particleDict:dx=0.02 -set system/sphSolution:timeStep/cfl=5 || exit 1
last=$(ls -d [0-9]* | sort -g | tail -n 1)
[ "$last" != "0" ] || { echo "no time directory written before the stop"; exit 1; }
[ -s "$last/fluid.vtp" ] || { echo "$last/fluid.vtp missing"; exit 1; }
grep -q "file=\"$last/fluid.vtp\"" fluid.pvd || { echo "fluid.pvd does not list $last/fluid.vtp"; exit 1; }
echo "guard stop OK: last good state $last/"
