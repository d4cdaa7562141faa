#!/usr/bin/env python3
"""One batch command three ways, the outputs compared byte for byte (issue 21, CONTRACTS.md section 13).

    batch_identity.py FDI WORKDIR MODE N OUT -- ARGS...

runs `FDI ARGS... -o OUT` once in WORKDIR/single, then in WORKDIR/MODE either
  shards: `FDI ARGS... --shard k/N -o part_k.json` for k = 1..N and `FDI merge part_N.json ...
          part_1.json -o OUT` (the parts in reverse order; --json passed on when ARGS have it), or
  mpi:    `MPIRUN --allow-run-as-root --oversubscribe -np N FDI ARGS... -o OUT` (MPIRUN from the
          environment variable FDI_MPIRUN),
each in its own directory with the same relative output name, so that the command lines recorded
in the outputs agree. OUT and standard output must be the same bytes, except for the value of
"created" (the time of writing) and, for the parts of select, "command" (the design's provenance
names `fdi merge` there). Exit 0 when identical, 1 naming the first differing line otherwise.

    batch_identity.py FDI WORKDIR mpi-bad N OUT -- GOOD ARGS... -- BAD ARGS...

plants a bad input on ranks 1..N-1: `FDI BAD ARGS... -o OUT` alone gives the expected exit status
and one-line message; `MPIRUN -np 1 FDI GOOD ARGS... -o OUT : -np N-1 FDI BAD ARGS... -o OUT` must
exit with that status, print that line exactly once (rank 0; mpirun adds its own banner), and
leave no OUT.
"""
import os
import re
import subprocess
import sys

BLANK = re.compile(r'("(?:created|command)": )"(?:[^"\\]|\\.)*"')


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} (in {cwd}) exited {p.returncode}:\n{p.stderr.decode()}")
    return p.stdout


def normalized(text, keys):
    return BLANK.sub(lambda m: m.group(1) + '"-"' if m.group(1)[1:-3] in keys else m.group(0), text)


def compare(what, a, b):
    if a == b:
        return 0
    la, lb = a.splitlines(), b.splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            print(f"FAIL: {what} differs at line {i + 1}:\n  one run: {x}\n  {mode:7s}: {y}")
            return 1
    print(f"FAIL: {what}: {len(la)} lines in one run, {len(lb)} in {mode}")
    return 1


def planted_bad_input(fdi, work, n, out, good, bad):
    os.makedirs(work, exist_ok=True)
    if os.path.exists(os.path.join(work, out)):
        os.remove(os.path.join(work, out))
    one = subprocess.run([fdi] + bad + ["-o", out], cwd=work, capture_output=True, timeout=60)
    lines = one.stderr.decode().splitlines()
    if one.returncode == 0 or len(lines) != 1 or os.path.exists(os.path.join(work, out)):
        sys.exit(f"FAIL: the bad input is not bad alone: exit {one.returncode}, stderr {lines}")
    mpirun = os.environ.get("FDI_MPIRUN", "mpirun")
    cmd = [mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "1", fdi] + good + ["-o", out, ":", "-np",
                                                                                          str(n - 1), fdi] + bad + ["-o", out]
    p = subprocess.run(cmd, cwd=work, capture_output=True, timeout=60)
    err = p.stderr.decode().splitlines()
    if p.returncode != one.returncode:
        sys.exit(f"FAIL: mpirun exited {p.returncode}, one process {one.returncode}:\n{p.stderr.decode()}")
    if err.count(lines[0]) != 1 or sum(1 for e in err if e.startswith("fdi:")) != 1:
        sys.exit(f"FAIL: the line '{lines[0]}' is not printed exactly once (and alone of fdi's):\n{p.stderr.decode()}")
    if os.path.exists(os.path.join(work, out)):
        sys.exit(f"FAIL: {out} was written")
    print(f"planted bad input on {n - 1} of {n} ranks: exit {p.returncode}, '{lines[0]}' once, no {out}")


if __name__ == "__main__":
    fdi, work, mode, n, out = sys.argv[1:6]
    assert sys.argv[6] == "--" and mode in ("shards", "mpi", "mpi-bad")
    if mode == "mpi-bad":
        rest = sys.argv[7:]
        cut = rest.index("--")
        planted_bad_input(fdi, work, int(n), out, rest[:cut], rest[cut + 1:])
        sys.exit(0)
    args, n = sys.argv[7:], int(n)
    single, other = os.path.join(work, "single"), os.path.join(work, mode)
    for d in (single, other):
        os.makedirs(d, exist_ok=True)
        for f in os.listdir(d):
            os.remove(os.path.join(d, f))
    stdout_one = run([fdi] + args + ["-o", out], single)
    if mode == "shards":
        for k in range(1, n + 1):
            run([fdi] + args + ["--shard", f"{k}/{n}", "-o", f"part_{k}.json"], other)
        merge = [fdi, "merge"] + [f"part_{k}.json" for k in range(n, 0, -1)] + (["--json"] if "--json" in args else [])
        stdout_other = run(merge + ["-o", out], other)
    else:
        mpirun = os.environ.get("FDI_MPIRUN", "mpirun")
        stdout_other = run([mpirun, "--allow-run-as-root", "--oversubscribe", "-np", str(n), fdi] + args + ["-o", out], other)
    select_parts = mode == "shards" and args[0] == "select"
    keys = {"created", "command"} if select_parts else {"created"}
    one = normalized(open(os.path.join(single, out), encoding="utf-8").read(), keys)
    two = normalized(open(os.path.join(other, out), encoding="utf-8").read(), keys)
    bad = compare(out, one, two)
    if args[0] != "select":  # select reports its batch time (merge: none)
        bad |= compare("standard output", stdout_one.decode(), stdout_other.decode())
    if bad:
        sys.exit(1)
    print(f"identical: {out} ({len(one)} bytes) and standard output, one run vs {mode} N = {n}")
