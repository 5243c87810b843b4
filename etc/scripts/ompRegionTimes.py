#!/usr/bin/env python3
"""Where a multi-threaded run loses time, per OpenMP parallel region.

    ompRegionTimes.py [--build build] [--skip 0.4] -- command [args...]

Runs the command with build/lib/libsphOmpRegionTimes.so preloaded (test/benchmark/
ompRegionTimes.cpp: built with the benchmarks) and prints, per region, the calls, the threads'
work (summed over the threads), their waiting for each other (imbalance, late wake-ups), the
master's fork/join time and the serial gap after the region, in ms, largest first, then the part
of the wait that is late starts (wake-ups) and the master's share of the work (0.5: balanced), with the
regions named from the symbol tables (nm -C). --skip leaves out the first seconds (the first
steps fault in every array). The command's own output goes to stdout unchanged. Example, the
dam break restarted at 0.3 s on 2 threads:

    OMP_NUM_THREADS=2 etc/scripts/ompRegionTimes.py -- build/bin/damBreakFoam -case myCase \\
        -set system/controlDict:startTime=0.3 -set system/controlDict:endTime=0.33
Standard library and binutils' nm only.
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def symbols(path, cache={}):
    """{offset: demangled name} of the functions in an ELF file."""
    if path not in cache:
        table = {}
        out = subprocess.run(["nm", "-C", path], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
        for line in out.splitlines():
            parts = line.split(" ", 2)
            if len(parts) == 3 and parts[0]:
                table[int(parts[0], 16)] = parts[2]
        cache[path] = table
    return cache[path]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--skip", default="0.4")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd:
        ap.error("no command given")
    lib = os.path.join(os.path.abspath(a.build), "lib", "libsphOmpRegionTimes.so")
    if not os.path.exists(lib):
        sys.exit(f"{lib} not found: build the target sphOmpRegionTimes")
    env = dict(os.environ, LD_PRELOAD=lib, SPH_REGION_SKIP=a.skip)
    p = subprocess.run(cmd, env=env, stderr=subprocess.PIPE, text=True)
    rows, total = [], None
    for line in p.stderr.splitlines():
        if not line.startswith("sphOmpRegionTimes: "):
            print(line, file=sys.stderr)
            continue
        fields = line.split()[1:]
        if fields[0] == "region":
            continue
        if fields[0] == "TOTAL":
            total = [float(x) for x in fields[2:]]
            continue
        m = re.fullmatch(r"(.*)\+0x([0-9a-f]+)", fields[0])
        name = symbols(m.group(1)).get(int(m.group(2), 16), fields[0]) if m else fields[0]
        name = re.sub(r"\(.*\)", "", name)
        rows.append((name, int(fields[1]), *[float(x) for x in fields[2:]]))
    rows.sort(key=lambda r: -(r[3] + r[4] + r[5]))
    print(f"{'region':72s} {'calls':>6s} {'work':>9s} {'wait':>8s} {'fork':>7s} {'gap':>7s} {'late':>7s} {'share':>6s}"
          "  (ms)")
    for name, calls, work, wait, fork, gap, late, share in rows:
        print(f"{name[-72:]:72s} {calls:6d} {work:9.2f} {wait:8.2f} {fork:7.2f} {gap:7.2f} {late:7.2f} {share:6.3f}")
    if total:
        work, wait, fork, gap, late, share = total
        threads = int(os.environ.get("OMP_NUM_THREADS", "0")) or None
        print(f"total: work {work:.1f} ms (threads summed), wait {wait:.1f} (late starts {late:.1f}), fork/join {fork:.1f},"
              f" serial gaps {gap:.1f}; the master's share of the work {share:.3f}")
        if threads:
            wall = work / threads + wait / threads + fork + gap
            print(f"about {wall:.1f} ms of wall time in regions and gaps, {100 * work / threads / wall:.1f}% of it "
                  f"the work itself on {threads} threads")
    sys.exit(p.returncode)


if __name__ == "__main__":
    main()
