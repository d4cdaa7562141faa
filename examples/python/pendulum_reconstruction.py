"""Sensor-fault reconstruction on the inverted pendulum (Tan & Habib, c. 2004) from Python.

    PYTHONPATH=build/python python3 examples/python/pendulum_reconstruction.py [OUT_DIR]

1. fdi.reconstruct designs the Bounded-Real-Lemma observer for the printed model (the paper's
   V = diag(1e5, 1e4, 1) and row order): gamma*, the gains L and W, verified independently
   (A - L C1 Hurwitz, ||xi -> e_f||_inf <= gamma); its design file is exported at 10 ms.
2. The paper's test 2 (designs/pendulum/scenario.toml: an incipient theta-sensor fault
   0.03 sin(2 pi (t - 20) / 40) for 20 <= t <= 80 s, sensor noise) and the same run without the
   fault go through fdi.Runtime; the observer's output fhat is the reconstructed fault.
3. OUT_DIR/pendulum_reconstruction.svg (the project's plot writer): fhat with and without the
   fault, and the fault the scenario injects (its expression, evaluated here).
The script checks that fhat (in 1 s moving averages: it is noisy, as the paper's) follows the
injected fault to within 10 % of its peak after the observer has settled, and stays within that
band on the fault-free run."""

import math
import os
import sys

import numpy as np

import fdi

ROOT = os.environ.get("FDI_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PENDULUM = os.path.join(ROOT, "designs", "pendulum")
OUT = sys.argv[1] if len(sys.argv) > 1 else "."

model = fdi.Model.load(os.path.join(PENDULUM, "model.toml"))
r = fdi.reconstruct(model, ts=0.01)
print(f"gamma* = {r.gamma:.8g} (verified: {r.verified}, ||xi -> e_f||_inf = {r.hinf:.6g}), "
      f"y1 = {r.y1}, y2 = {r.y2}, V: {r.V_source}")
print("observer poles", np.round(r.observer_poles, 4))
assert r.verified and r.observer_stable

runtime = fdi.Runtime(r.design)
scenario = os.path.join(PENDULUM, "scenario.toml")
runs = {}
for label, faults in (("faulty", True), ("fault-free", False)):
    log = fdi.simulate(model, scenario, faults=faults).log
    runs[label] = runtime.run(np.column_stack([log.column(s) for s in runtime.signals]))
out = runs["faulty"]
t = out.time
injected = np.where((t >= 20.0) & (t <= 80.0), 0.03 * np.sin(2 * math.pi * (t - 20.0) / 40.0), 0.0)  # the scenario's expression
# fhat is noisy (the velocity sensors' noise passes through W): compared as 1 s moving averages
settled = t >= 5.0


def smooth(x):
    return np.convolve(x, np.ones(100) / 100, mode="same")


error = np.abs(smooth(out.fhat[:, 0] - injected)[settled]).max()
quiet = np.abs(smooth(runs["fault-free"].fhat[:, 0])[settled]).max()
print(f"{out.fhat_names[0]} (1 s averages): max |fhat - f| = {error:.3g}, fault-free max |fhat| = {quiet:.3g} "
      f"(peak of f 0.03)")
assert error < 0.1 * 0.03 and quiet < 0.1 * 0.03

svg = os.path.join(OUT, "pendulum_reconstruction.svg")
fdi.plot_traces(svg, t, {"fhat (faulty run)": out.fhat[:, 0], "injected f_theta": injected,
                         "fhat (fault-free run)": runs["fault-free"].fhat[:, 0]},
                title="pendulum: reconstruction of the theta-sensor fault (Tan & Habib, test 2)", panel_height=110)
print("wrote", svg)
