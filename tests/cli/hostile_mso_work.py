#!/usr/bin/env python3
"""Bounded MSO enumeration work (issue 18 item 5).

Usage: hostile_mso_work.py FDI WORKDIR CASE

The structure generated here has one unknown measured by 200 equations (redundancy 199): every
subset of two or more equations is PSO, so the recursion of the MSO algorithm visits
exponentially many nodes between two new sets and --max-mso alone never bounds it. Cases:
  default   no option: exit 0 within 20 s, stderr one line "stopped after W units of work / N
            recursion nodes (...); raise --max-mso-work", the --json output with mso_complete
            false, mso_work.limited true, units >= the default limit, and every listed set a
            pair of equations (an MSO set of this structure).
  small     --max-mso-work 10000000: the same stop, units within one node's work of 10^7, and at
            least one set (the first descent to a pair costs about sum 2k(k+1) = 5.4e6 units).
  complete  a 10-equation star: mso_complete true, mso_work.limited false, C(10, 2) = 45 sets.
  bad_zero, bad_negative, bad_text: exit 2, one line naming --max-mso-work, no stdout.
"""
import json
import os
import subprocess
import sys
import time


def star(path, n):
    with open(path, "w") as f:
        f.write('format = "fdi-structure/1"\nname = "star%d"\nunknowns = ["x"]\n' % n)
        f.write("known = [" + ", ".join('"y%d"' % i for i in range(n)) + "]\nfaults = []\n[equations]\n")
        for i in range(n):
            f.write('e%d = ["x", "y%d"]\n' % (i, i))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


# The time bound is of the Release build; a sanitizer build (FDI_SANITIZE: ASan + UBSan, 5-10x
# slower) sets FDI_TEST_TIME_SCALE (hostile_mso_work.cmake), and the bound scales with it.
TIME_SCALE = float(os.environ.get("FDI_TEST_TIME_SCALE", "1"))


def run(fdi, args, limit_s):
    limit_s *= TIME_SCALE
    t0 = time.monotonic()
    p = subprocess.run([fdi] + args, capture_output=True, text=True, timeout=limit_s + 30)
    dt = time.monotonic() - t0
    print("fdi %s: rc %d, %.2f s, stderr %r" % (" ".join(args), p.returncode, dt, p.stderr.strip()))
    if p.returncode < 0:
        fail("killed by signal %d" % -p.returncode)
    if dt > limit_s:
        fail("took %.2f s > %g s" % (dt, limit_s))
    return p


def check_stop(p, n, min_units, max_units):
    if p.returncode != 0:
        fail("exit %d, expected 0 (an incomplete enumeration is a result)" % p.returncode)
    lines = p.stderr.strip().splitlines()
    if len(lines) != 1 or "units of work /" not in lines[0] or "recursion nodes" not in lines[0] \
            or not lines[0].endswith("; raise --max-mso-work"):
        fail("stderr is not the one-line work stop: %r" % p.stderr)
    j = json.loads(p.stdout)
    w = j["mso_work"]
    if j["mso_complete"] is not False or w["limited"] is not True:
        fail("mso_complete %r, mso_work %r" % (j["mso_complete"], w))
    if not (min_units <= w["units"] <= max_units):
        fail("units %d outside [%d, %d]" % (w["units"], min_units, max_units))
    if "stopped after %d units of work / %d recursion nodes" % (w["units"], w["nodes"]) not in lines[0]:
        fail("message does not state the units and nodes of --json")
    sets = j["mso"]
    if len(sets) >= n * (n - 1) // 2:
        fail("all %d sets found: the case does not exercise the stop" % len(sets))
    for s in sets:
        if len(s) != 2 or len(set(s)) != 2:
            fail("set %r is not a pair of equations" % s)


def main():
    fdi, work, case = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    big = os.path.join(work, "star200.toml")
    star(big, 200)
    node = 201 * 400  # one node of the 200-equation star: 201 passes over 200 rows + 200 entries
    if case == "default":
        p = run(fdi, ["structure", big, "--json"], 20)
        check_stop(p, 200, 200_000_000, 200_000_000 + node)
    elif case == "small":
        p = run(fdi, ["structure", big, "--json", "--max-mso-work", "10000000"], 10)
        check_stop(p, 200, 10_000_000, 10_000_000 + node)
        if not json.loads(p.stdout)["mso"]:
            fail("no set found within 10^7 units")
    elif case == "complete":
        small = os.path.join(work, "star10.toml")
        star(small, 10)
        p = run(fdi, ["structure", small, "--json"], 10)
        j = json.loads(p.stdout)
        if p.returncode != 0 or p.stderr.strip():
            fail("rc %d, stderr %r" % (p.returncode, p.stderr))
        if j["mso_complete"] is not True or j["mso_work"]["limited"] is not False or len(j["mso"]) != 45:
            fail("complete star10: %r %r %d sets" % (j["mso_complete"], j["mso_work"], len(j["mso"])))
        if sorted(tuple(sorted(s)) for s in j["mso"]) != sorted(
                tuple(sorted(("e%d" % a, "e%d" % b))) for a in range(10) for b in range(a + 1, 10)):
            fail("the sets of star10 are not its 45 pairs")
    elif case.startswith("bad_"):
        value = {"bad_zero": "0", "bad_negative": "-5", "bad_text": "many"}[case]
        p = run(fdi, ["structure", big, "--max-mso-work", value], 10)
        lines = p.stderr.strip().splitlines()
        if p.returncode != 2 or len(lines) != 1 or "--max-mso-work" not in lines[0] or p.stdout:
            fail("rc %d, stderr %r, stdout %r" % (p.returncode, p.stderr, p.stdout[:200]))
    else:
        fail("unknown case " + case)
    print("OK " + case)


if __name__ == "__main__":
    main()
