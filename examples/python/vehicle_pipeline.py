"""The vehicle pipeline from Python (Ho & Ossmann 2014, the ROboMObil single-track model):
residual selection -> thresholds from fault-free simulations -> the runtime over a faulty log.

    PYTHONPATH=build/python python3 examples/python/vehicle_pipeline.py [OUT_DIR]

1. fdi.select designs the least-order exact generator of every achievable signature, ranks them
   by their robustness over the parameter box and keeps a set that isolates the faults
   (a small optimisation budget here, so that the script runs in seconds).
2. Thresholds: the largest |r_i| over fault-free runs (parameters drawn from the box, sensor
   noise; one seed each) times a margin, written into the design document's residual
   generators ("threshold", docs/design_file.md) with a hold time; fdi.Runtime checks the document.
3. The faulty scenario (a yaw-rate sensor offset at 2.5 s, a traction-motor torque offset at
   6.5 s) through the runtime: the events, and an SVG of |r_i| with its threshold per residual
   written by the project's plot writer (OUT_DIR/vehicle_pipeline.svg).
The script checks what it prints: no alarm on a fault-free run it did not use for the thresholds,
each fault detected after it starts, f_TML isolated. (With J = |r| the yaw-rate offset is detected
but not isolated; `fdi pipeline`, with filtered evaluations and faster poles, isolates both.)"""

import json
import os
import sys

import numpy as np

import fdi

ROOT = os.environ.get("FDI_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
VEHICLE = os.path.join(ROOT, "designs", "vehicle")
OUT = sys.argv[1] if len(sys.argv) > 1 else "."
MARGIN = 1.5      # threshold = MARGIN * the largest fault-free |r_i|
TRAINING = 10     # fault-free runs for the thresholds


def samples(runtime, log):
    """The log's columns in the runtime's sample layout."""
    return np.column_stack([log.column(s) for s in runtime.signals])


model = fdi.Model.load(os.path.join(VEHICLE, "model.toml"))
selection = fdi.select(model, budget=40, polish=0, tune_budget=0, ts=0.01)
print(f"selected {len(selection.selected)} of {len(selection.signatures)} candidates; "
      f"isolability classes {selection.isolability_classes}")

# 2. thresholds from fault-free runs
runtime = fdi.Runtime(selection.design)
faultfree = os.path.join(VEHICLE, "scenario_faultfree.toml")
peak = np.zeros(len(selection.selected))
for seed in range(TRAINING):
    log = fdi.simulate(model, faultfree, seed=seed).log
    peak = np.maximum(peak, np.abs(runtime.run(samples(runtime, log)).residual).max(axis=0))
doc = json.loads(selection.design.json())
for g, p in zip(doc["residual_generators"], peak):
    g["threshold"] = float(MARGIN * p)
# a bit held 0.2 s after J drops below the threshold (the hold `fdi pipeline` derives for this plant)
doc["decision"].update(hold_time=0.2)
design_path = os.path.join(OUT, "vehicle_design.json")
with open(design_path, "w") as f:
    json.dump(doc, f, indent=1)
runtime = fdi.Runtime(design_path)

check = runtime.run(samples(runtime, fdi.simulate(model, faultfree, seed=1000).log))
print(f"fault-free run (seed 1000): {len(check.events)} events")
assert not check.events, check.events

# 3. the faulty scenario
log = fdi.simulate(model, os.path.join(VEHICLE, "scenario.toml")).log
out = runtime.run(samples(runtime, log))
for e in out.events:
    print(f"  {e.time:6.2f} s  {e.kind:9s} {' '.join(e.faults)}")
detected = [e.time for e in out.events if e.kind == "detected"]
assert detected and 2.5 <= detected[0] < 3.5, "the yaw-rate sensor offset (2.5 .. 3.5 s) is detected"
assert any(6.5 <= t < 7.5 for t in detected), "the torque offset (6.5 .. 7.5 s) is detected"
assert any(e.kind == "isolated" and e.faults == ["f_TML"] and 6.5 <= e.time < 8.0 for e in out.events)

columns = {}
for i, name in enumerate(out.rows):
    columns["J_" + name] = out.value[:, i]
    columns["threshold_" + name] = np.full(out.samples, out.thresholds[i])
svg = os.path.join(OUT, "vehicle_pipeline.svg")
fdi.plot_traces(svg, out.time, columns, title="vehicle: |r_i| and thresholds, f_r at 2.5-3.5 s, f_TML at 6.5-7.5 s",
                panel_height=70)
print("wrote", svg, "and", design_path)
