#!/bin/bash
# runTutorial.sh SOURCE_DIR BUILD_DIR TUTORIAL WORK_DIR [ARGS...]
# Copies SOURCE_DIR/TUTORIAL into WORK_DIR/<tutorial path> (keeping the relative location of
# etc/RunFunctions through SPH_PROJECT_DIR), runs its Allrun with ARGS and returns its status.
set -eu
source=$1 build=$2 tutorial=$3 work=$4
shift 4
. "$source/test/copyTutorial.sh"
copyTutorial "$source" "$tutorial" "$work"
export SPH_PROJECT_DIR=$source SPH_BUILD_DIR=$build
./Allrun "$@"
