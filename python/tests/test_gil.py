"""The GIL is released while the library computes: a Python thread keeps running while another
thread is inside a long fdi.select (about a second). With the GIL held the main thread would stop
for the whole call (the largest gap between its loop iterations would be the call's duration);
released, the gaps are the scheduler's (milliseconds)."""

import threading
import time

import fdi


def test_main_thread_runs_during_select(vehicle):
    done = {}

    def work():
        t0 = time.perf_counter()
        done["selection"] = fdi.select(vehicle, budget=150, polish=0, tune_budget=0)
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    gap = 0.0
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        gap = max(gap, now - last)
        last = now
    worker.join()
    assert done["selection"].selected
    assert done["seconds"] > 0.3, "the call must be long enough to tell"
    assert gap < 0.25 * done["seconds"], (gap, done["seconds"])
