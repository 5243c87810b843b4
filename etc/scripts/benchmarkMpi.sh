#!/bin/bash
# Strong scaling of damBreakFoam -parallel on this machine (issue #16): the damBreak2D tutorial at
# dx 0.005, one process x 2 threads against 2 processes x 1 thread, in a restart window (0.1 to
# 0.15 s of the flow, after a one-process run to 0.1 s), the two interleaved, REPEATS times each.
# Appends one row a run to benchmarks/mpi.csv (see its header) and prints the median ratio.
# Usage: etc/scripts/benchmarkMpi.sh [REPEATS (3)] [DX (0.005)]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${SPH_BUILD_DIR:-$root/build}/bin
repeats=${1:-3} dx=${2:-0.005}
command -v mpiexec > /dev/null || { echo "benchmarkMpi: mpiexec not found (etc/installDependencies mpi)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$root/test/copyTutorial.sh"
copyTutorial "$root" tutorials/damBreakFoam/damBreak2D "$work/case"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
set=(-set "system/particleDict:dx=$dx" -set system/controlDict:writeInterval=0.05)
"$bin/generateParticles" "${set[@]}" > log.generateParticles
OMP_NUM_THREADS=2 "$bin/damBreakFoam" "${set[@]}" -set system/controlDict:endTime=0.1 > log.start
window=("${set[@]}" -set system/controlDict:endTime=0.15 -set system/controlDict:startFrom=latestTime)
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
today=$(date +%F)
seconds() { sed -n 's/^End: \([0-9]*\) steps in \([0-9.]*\) \(s\|min\).*/\1 \2 \3/p' "$1" | awk '{print $1, ($3 == "min" ? 60 * $2 : $2)}'; }
ratios=()
for rep in $(seq "$repeats"); do
    rm -rf 0.15
    OMP_NUM_THREADS=2 "$bin/damBreakFoam" "${window[@]}" > log.threads
    read -r steps1 t1 < <(seconds log.threads)
    rm -rf 0.15
    OMP_NUM_THREADS=1 mpiexec -np 2 "$bin/damBreakFoam" -parallel "${window[@]}" > log.processes
    read -r steps2 t2 < <(seconds log.processes)
    echo "damBreak2D,window,$dx,1,2,$steps1,$t1,,$commit,$today" >> "$root/benchmarks/mpi.csv"
    echo "damBreak2D,window,$dx,2,1,$steps2,$t2,,$commit,$today" >> "$root/benchmarks/mpi.csv"
    ratios+=("$(awk -v a="$t2" -v b="$t1" 'BEGIN {printf "%.3f", a / b}')")
    echo "repeat $rep: 1 process x 2 threads ${t1} s, 2 processes x 1 thread ${t2} s (ratio ${ratios[-1]})"
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{r[NR] = $1} END {print "median ratio (2 processes / 2 threads):", r[int((NR + 1) / 2)], "spread", r[1], "-", r[NR]}'
