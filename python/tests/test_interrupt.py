"""Ctrl-C stops a long fdi.select: the binding runs the candidate batch on a worker thread and
polls PyErr_CheckSignals every 50 ms from the calling thread; a pending KeyboardInterrupt sets the
batch's cancel flag (run_batch polls it between and inside its jobs), so the call raises
KeyboardInterrupt within about 0.1 s instead of finishing. The select runs in a child Python
process sent SIGINT 0.5 s into the call (a budget that takes far longer than the test allows:
without the poll the child would still be computing at the timeout, and the test fails)."""

import os
import signal
import subprocess
import sys
import time

from conftest import DESIGNS

CHILD = r"""
import sys, time
import fdi
model = fdi.Model.load(sys.argv[1])
out = sys.argv[2]
print("start", flush=True)
t0 = time.perf_counter()
try:
    sel = fdi.select(model, budget=200000, polish=0, tune_budget=0)
except KeyboardInterrupt:
    print("interrupted %.3f" % (time.perf_counter() - t0), flush=True)
    sys.exit(3)
sel.design.write(out)
print("finished %.3f" % (time.perf_counter() - t0), flush=True)
"""


def test_sigint_interrupts_select(tmp_path):
    out = tmp_path / "selected.json"
    child = subprocess.Popen([sys.executable, "-c", CHILD, os.path.join(DESIGNS, "vehicle", "model.toml"), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline().strip() == "start"
        time.sleep(0.5)
        assert child.poll() is None, "the select must still be running when the signal comes"
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=20)
        latency = time.perf_counter() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 3, (child.returncode, stdout, stderr)
    assert stdout.startswith("interrupted"), stdout
    assert latency < 1.0, f"KeyboardInterrupt {latency:.3f} s after SIGINT"
    assert not out.exists()
