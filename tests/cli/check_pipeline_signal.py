#!/usr/bin/env python3
"""fdi pipeline under a termination signal (issue 23 item 3, review).

usage: check_pipeline_signal.py FDI VEHICLE_DESIGNS_DIR OUTDIR

1. SIGINT to the pipeline while a step runs: the pipeline dies of SIGINT (return code -2), and
   neither DIR nor its temporary directory .DIR.pipeline-* is left beside it.
2. SIGTERM to the step's own process (the pipeline's child): the pipeline exits 1 with one line
   naming the step and "killed by signal 15", and leaves nothing either.
The pipeline runs enough fault-free runs (--runs 4000) that its thresholds step lasts seconds.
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


def start(fdi, designs, out):
    cmd = [fdi, "pipeline", f"{designs}/model.toml", "--scenario", f"{designs}/scenario.toml", "-o", out,
           "--runs", "4000", "--threads", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    # Wait until the temporary directory exists and a step (child process) runs.
    parent, name = os.path.split(out)
    for _ in range(400):
        if glob.glob(os.path.join(parent, "." + name + ".pipeline-*")) and children(p.pid):
            return p
        if p.poll() is not None:
            sys.exit(f"the pipeline ended before the signal: {p.returncode} {p.stderr.read()}")
        time.sleep(0.025)
    p.kill()
    sys.exit("no step started within 10 s")


def left(out):
    parent, name = os.path.split(out)
    return glob.glob(os.path.join(parent, "." + name + ".pipeline-*")) + ([out] if os.path.exists(out) else [])


def main():
    fdi, designs, outdir = sys.argv[1:4]
    out = os.path.join(outdir, "pipeline_signal")
    p = start(fdi, designs, out)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    if p.returncode != -signal.SIGINT:
        sys.exit(f"SIGINT: return code {p.returncode} (expected {-signal.SIGINT}), stderr {err!r}")
    if left(out):
        sys.exit(f"SIGINT: left behind {left(out)}")

    p = start(fdi, designs, out)
    step = children(p.pid)[0]
    os.kill(step, signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    lines = [x for x in err.splitlines() if x]
    if p.returncode != 1 or len(lines) != 1 or "killed by signal 15" not in lines[0]:
        sys.exit(f"step killed: return code {p.returncode}, stderr {err!r}")
    if left(out):
        sys.exit(f"step killed: left behind {left(out)}")
    print(f"SIGINT: died of it, nothing left; step killed: {lines[0][:60]}... killed by signal 15, nothing left")


if __name__ == "__main__":
    main()
