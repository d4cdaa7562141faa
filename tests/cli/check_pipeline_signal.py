#!/usr/bin/env python3
"""fdi pipeline under a termination signal (issue 23 item 3, review).

usage: check_pipeline_signal.py FDI VEHICLE_DESIGNS_DIR OUTDIR

1. SIGINT to the pipeline while a step runs: the pipeline dies of SIGINT (return code -2), and
   neither DIR nor its temporary directory .DIR.pipeline-* is left beside it.
2. SIGTERM to the step's own process (the pipeline's child): the pipeline exits 1 with one line
   naming the step and "killed by signal 15", and leaves nothing either.
The pipeline runs enough fault-free runs (--runs 4000) that its thresholds step lasts seconds; both
signals are sent only once that step's process is visible (bounded wait), so neither lands between steps.
The pipeline runs in its own session (process group); on any failure or timeout the whole group is
killed before exiting, so no 4000-run pipeline is left running.
Exit 1 with the reason on the first failure.
"""
import glob
import os
import signal
import subprocess
import sys
import time


def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(x) for x in f.read().split()]
    except OSError:
        return []


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return [x.decode(errors="replace") for x in f.read().split(b"\0") if x]
    except OSError:
        return []


def fail(p, reason):
    """Kill the pipeline and its steps (its own process group), then exit 1 with reason."""
    if p is not None:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except OSError:
            pass
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass
    sys.exit(reason)


def start(fdi, designs, out):
    """Start the pipeline; return (p, pid of its running thresholds step)."""
    cmd = [fdi, "pipeline", f"{designs}/model.toml", "--scenario", f"{designs}/scenario.toml", "-o", out,
           "--runs", "4000", "--threads", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    # Wait (at most 20 s) until the temporary directory exists and the thresholds step runs.
    parent, name = os.path.split(out)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        if glob.glob(os.path.join(parent, "." + name + ".pipeline-*")):
            for c in children(p.pid):
                if "thresholds" in cmdline(c)[1:2]:
                    return p, c
        if p.poll() is not None:
            fail(p, f"the pipeline ended before the signal: {p.returncode} {p.stderr.read()}")
        time.sleep(0.01)
    fail(p, "no thresholds step visible within 20 s")


def left(out):
    parent, name = os.path.split(out)
    return glob.glob(os.path.join(parent, "." + name + ".pipeline-*")) + ([out] if os.path.exists(out) else [])


def main():
    fdi, designs, outdir = sys.argv[1:4]
    out = os.path.join(outdir, "pipeline_signal")
    p, _ = start(fdi, designs, out)
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        fail(p, "SIGINT: the pipeline did not end within 30 s")
    if p.returncode != -signal.SIGINT:
        fail(p, f"SIGINT: return code {p.returncode} (expected {-signal.SIGINT}), stderr {err!r}")
    if left(out):
        fail(p, f"SIGINT: left behind {left(out)}")

    p, step = start(fdi, designs, out)
    try:
        os.kill(step, signal.SIGTERM)
    except OSError as e:
        fail(p, f"step killed: SIGTERM to the thresholds step {step}: {e}")
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        fail(p, "step killed: the pipeline did not end within 30 s")
    lines = [x for x in err.splitlines() if x]
    if p.returncode != 1 or len(lines) != 1 or "killed by signal 15" not in lines[0]:
        fail(p, f"step killed: return code {p.returncode}, stderr {err!r}")
    if left(out):
        fail(p, f"step killed: left behind {left(out)}")
    print(f"SIGINT: died of it, nothing left; step killed: {lines[0][:60]}... killed by signal 15, nothing left")


if __name__ == "__main__":
    main()
