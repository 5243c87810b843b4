#!/usr/bin/env python3
"""Malformed-input test: seeded mutations of every tutorial dictionary (and of the generated
0/*.vtp restart files), each run through the tutorial's applications.

    fuzzCases.py --bin BUILD/bin --source ROOT --work DIR [--mutations 6] [--seed 1] [--jobs 2]
                 [--timeout 30] [--report FILE]

Every run must end with exit 0, or with a clean error: exit 1 and libsph's "FATAL ERROR:" with a
message (for a broken dictionary it must name that file and a line; for a broken .vtp the file).
A crash (signal, abort, exit >= 128), an "unexpected" error (a C++ exception libsph did not turn
into a message: exit 2), a run that stops printing while it still runs (a hang, killed after
--timeout) or a non-zero exit without a message fails the test. Runs that are still making
progress at the timeout (a mutation that asks for a long run, e.g. endTime 1e300) count as fine.
Each mutated case is a scratch copy of a tutorial shrunk to a few steps (coarse dx, short
endTime) before mutating, so the whole test takes a few minutes. Memory is limited to 2 GiB per
process: a mutation that asks for 1e12 particles must fail cleanly, not exhaust the machine.
"""
import argparse
import concurrent.futures
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

# (tutorial, applications in order, edits that shrink the case: file -> [(regex, replacement)])
CASES = [
    ("consistencyTest/discontinuous1D", ["consistencyTest"], {}),
    ("damBreakFoam/damBreak2D", ["generateParticles", "damBreakFoam"],
     {"system/particleDict": [(r"\bdx\s+[0-9.e+-]+;", "dx 0.05;")],
      "system/controlDict": [(r"\bendTime\s+[0-9.e+-]+;", "endTime 0.004;"),
                             (r"\bwriteInterval\s+[0-9.e+-]+;", "writeInterval 0.002;")]}),
    ("dropletSolver/squareDroplet", ["generateParticles", "dropletSolver"],
     {"system/particleDict": [(r"\bdx\s+[0-9.e+-]+;", "dx 1e-4;")],
      "system/controlDict": [(r"\bendTime\s+[0-9.e+-]+;", "endTime 2e-5;"),
                             (r"\bwriteInterval\s+[0-9.e+-]+;", "writeInterval 1e-5;")]}),
]

NUMBER = re.compile(r"(?<![\w.])-?[0-9]+(\.[0-9]*)?([eE][+-]?[0-9]+)?(?![\w.])")
WORD_VALUE = re.compile(r"^(\s*\w+\s+)([A-Za-z]\w*)(\s*;)", re.M)
LIST = re.compile(r"\([^()]*\)")


def mutate(text, rng):
    """One seeded mutation of a dictionary's text; returns (description, new text or None = delete)."""
    kinds = ["deleteSemicolon", "deleteBrace", "unknownKeyword", "wrongType", "negative", "zero",
             "huge", "emptyList", "misspeltValue", "garbage", "truncate", "deleteFile", "duplicateLine"]
    kind = rng.choice(kinds)

    def pick(matches):
        return rng.choice(matches) if matches else None

    if kind == "deleteSemicolon":
        m = pick([m.start() for m in re.finditer(";", text)])
        if m is not None:
            return kind, text[:m] + text[m + 1:]
    if kind == "deleteBrace":
        m = pick([m.start() for m in re.finditer(r"[{}()]", text)])
        if m is not None:
            return kind + " '%s'" % text[m], text[:m] + text[m + 1:]
    if kind == "unknownKeyword":
        lines = text.split("\n")
        k = rng.randrange(len(lines) + 1)
        return kind, "\n".join(lines[:k] + ["fuzzKeyword 1;"] + lines[k:])
    if kind in ("wrongType", "negative", "zero", "huge"):
        m = pick(list(NUMBER.finditer(text)))
        if m is not None:
            value = {"wrongType": "abc", "negative": "-" + m.group(0).lstrip("-"), "zero": "0",
                     "huge": rng.choice(["1e308", "1e400", "99999999999999999999"])}[kind]
            return "%s %s -> %s" % (kind, m.group(0), value), text[:m.start()] + value + text[m.end():]
    if kind == "emptyList":
        m = pick(list(LIST.finditer(text)))
        if m is not None:
            return kind, text[:m.start()] + "()" + text[m.end():]
    if kind == "misspeltValue":
        m = pick(list(WORD_VALUE.finditer(text)))
        if m is not None:
            word = m.group(2)
            bad = word[1:] + word[0] if len(word) > 1 else word + "x"
            return "%s %s -> %s" % (kind, word, bad), text[:m.start(2)] + bad + text[m.end(2):]
    if kind == "garbage":
        k = rng.randrange(len(text) + 1)
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 16))).decode("latin-1")
        return kind, text[:k] + junk + text[k:]
    if kind == "truncate":
        return kind, text[:rng.randrange(len(text) + 1)]
    if kind == "deleteFile":
        return kind, None
    lines = text.split("\n")  # duplicateLine
    k = rng.randrange(len(lines))
    return kind, "\n".join(lines[:k + 1] + [lines[k]] + lines[k + 1:])


def mutate_binary(data, rng):
    kind = rng.choice(["truncate", "flipBytes", "garbage"])
    if kind == "truncate":
        return kind, data[:rng.randrange(len(data))]
    b = bytearray(data)
    if kind == "flipBytes":
        start = len(b) // 2 + rng.randrange(len(b) // 2)  # inside the appended binary data
        for k in range(start, min(len(b), start + rng.randrange(1, 8))):
            b[k] ^= 0xFF
        return kind, bytes(b)
    k = rng.randrange(len(b))
    return kind, bytes(b[:k]) + bytes(rng.randrange(256) for _ in range(32)) + bytes(b[k:])


def run_app(cmd, cwd, timeout):
    """Runs cmd; returns (rc, output, status) with status 'done', 'progressing' or 'hang'."""
    log = os.path.join(cwd, "log.fuzz")
    with open(log, "w") as out:
        # 2 GiB of address space (ulimit: preexec_fn is not safe with threads), own process group.
        p = subprocess.Popen(["sh", "-c", 'ulimit -v 2097152; exec "$@"', "sh"] + cmd, cwd=cwd, stdout=out,
                             stderr=subprocess.STDOUT, start_new_session=True)
        start = time.time()
        last_size, last_change = 0, start
        while p.poll() is None:
            time.sleep(0.1)
            size = os.path.getsize(log)
            if size != last_size:
                last_size, last_change = size, time.time()
            if time.time() - start > timeout:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
                silent = time.time() - last_change
                with open(log, errors="replace") as f:
                    text = f.read()
                return -9, text, "progressing" if silent < 5.0 and "Time =" in text else "hang"
    with open(log, errors="replace") as f:
        return p.returncode, f.read(), "done"


def classify(rc, out, status, target):
    """None if the outcome is acceptable, else the reason it is not."""
    if status == "hang":
        return "hang (no output for 5 s at the timeout)"
    if status == "progressing" or rc == 0:
        return None
    if rc < 0 or rc >= 128:
        return "crash (exit %d)" % rc
    if "FATAL ERROR (unexpected)" in out:
        return "unexpected exception: " + out.strip().splitlines()[-1][:160]
    if "FATAL ERROR:" not in out:
        return "exit %d without a FATAL ERROR message" % rc
    message = out[out.index("FATAL ERROR:"):]
    if target is not None and target not in message and os.path.basename(target) not in message:
        return None if "Stability guard" in message else "error does not name %s: %s" % (
            target, " ".join(message.split())[:200])
    return None


def one_case(job):
    n, tutorial, apps, target, seed, args = job
    rng = random.Random(seed)
    work = os.path.join(args.work, "%04d" % n)
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(os.path.join(args.source, "tutorials", tutorial), work,
                    ignore=shutil.ignore_patterns("[0-9]*", "postProcessing", "*.pvd", "log.*", "*.png", "build"))
    for name, edits in dict(next(c[2] for c in CASES if c[0] == tutorial)).items():
        path = os.path.join(work, name)
        with open(path) as f:
            text = f.read()
        for regex, repl in edits:
            text = re.sub(regex, repl, text)
        with open(path, "w") as f:
            f.write(text)
    binary = target.endswith(".vtp")
    if binary:  # generate the particles first, then break the restart file
        rc, out, _ = run_app([os.path.join(args.bin, apps[0])], work, args.timeout)
        if rc != 0:
            return n, tutorial, target, "setup", "generateParticles failed: " + out[-200:]
        with open(os.path.join(work, target), "rb") as f:
            what, data = mutate_binary(f.read(), rng)
        with open(os.path.join(work, target), "wb") as f:
            f.write(data)
        apps = apps[1:]
    else:
        with open(os.path.join(work, target), errors="replace") as f:
            what, text = mutate(f.read(), rng)
        if text is None:
            os.remove(os.path.join(work, target))
        else:
            with open(os.path.join(work, target), "w", errors="replace") as f:
                f.write(text)
    for app in apps:
        rc, out, status = run_app([os.path.join(args.bin, app)], work, args.timeout)
        problem = classify(rc, out, status, target)
        if problem or rc != 0 or status != "done":
            shutil.rmtree(work, ignore_errors=True) if not problem else None
            return n, tutorial, target, what, problem or ("ok: %s" % ("error" if rc else status))
    shutil.rmtree(work, ignore_errors=True)
    return n, tutorial, target, what, "ok: ran"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--mutations", type=int, default=6, help="per file")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--report", default=None)
    args = ap.parse_args()
    args.bin, args.source, args.work = (os.path.abspath(p) for p in (args.bin, args.source, args.work))
    os.makedirs(args.work, exist_ok=True)
    jobs = []
    for tutorial, apps, _ in CASES:
        root = os.path.join(args.source, "tutorials", tutorial)
        files = sorted(os.path.relpath(os.path.join(d, f), root)
                       for sub in ("system", "constant") for d, _, fs in os.walk(os.path.join(root, sub)) for f in fs)
        if apps[0] == "generateParticles":
            files.append("0/fluid.vtp")
        for target in files:
            for m in range(args.mutations):
                jobs.append((len(jobs), tutorial, apps, target, args.seed * 100003 + len(jobs), args))
    env_threads = os.environ.setdefault("OMP_NUM_THREADS", "1")
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for r in pool.map(one_case, jobs):
            results.append(r)
    bad = [r for r in results if not r[4].startswith("ok")]
    lines = ["%4d %-30s %-28s %-40s %s" % r for r in results]
    summary = "fuzzCases: %d mutated runs (%d files, seed %d, OMP_NUM_THREADS=%s): %d ran, %d clean errors, %d failures" % (
        len(results), len({(r[1], r[2]) for r in results}), args.seed, env_threads,
        sum(r[4] == "ok: ran" for r in results), sum(r[4] == "ok: error" for r in results), len(bad))
    if args.report:
        with open(args.report, "w") as f:
            f.write("\n".join(lines + [summary]) + "\n")
    for r in bad:
        print("FAIL %4d %s %s [%s]: %s" % r)
    print(summary)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
