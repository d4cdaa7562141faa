"""Parameter-estimation diagnosis of the winding process from Python (Isermann 2005, sec. 4.1;
the IAR winding-process paper, sec. 5-6).

    PYTHONPATH=build/python python3 examples/python/winding_estimation.py [OUT_DIR]

The spec designs/winding/estimation.toml (sets Es1-Es5, ELS, long horizon lambda = 1) and the
scenario designs/winding/scenario.toml (steps on u1, u2, u3, an Omega2 sensor bias from t = 30 s)
in the setting that isolates the bias in designs/winding/README.md's Monte Carlo table: a short
horizon lambda = 0.95 and 40 dB SNR (the scenario's noise sigmas / 10). Both are written to OUT_DIR
as edited copies of the files, then:
1. fdi.simulate gives the log; fdi.estimate runs the diagnosis (per set two square-root ELS
   estimators, residuals theta_long - theta_short against k sqrt(Var_long + Var_short), the degrees
   of variation, the indicators F_m from the signature table, the events);
2. OUT_DIR/winding_estimation.svg (the project's plot writer): the multiple-fault indicator F_m of
   every fault (0 while nothing is detected) and the degree of variation of each set.
The script checks that nothing is detected before the bias and that Omega2 is isolated after it."""

import os
import re
import sys

import numpy as np

import fdi

ROOT = os.environ.get("FDI_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
WINDING = os.path.join(ROOT, "designs", "winding")
OUT = sys.argv[1] if len(sys.argv) > 1 else "."


def edited(name, edit):
    with open(os.path.join(WINDING, name)) as f:
        text = edit(f.read())
    path = os.path.join(OUT, "winding_" + name)
    with open(path, "w") as f:
        f.write(text)
    return path


spec = edited("estimation.toml", lambda s: re.sub(r"(?m)^short_forgetting *= *0\.99", "short_forgetting = 0.95", s))


def quieter(text):  # the [noise] sigmas / 10: 20 dB -> 40 dB
    head, noise = text.split("[noise]", 1)
    body, rest = noise.split("[[faults]]", 1)
    body = re.sub(r"(?m)^(\w+ *= *)([0-9.eE+-]+)", lambda m: m.group(1) + repr(float(m.group(2)) / 10), body)
    return head + "[noise]" + body + "[[faults]]" + rest


scenario = edited("scenario.toml", quieter)
model = fdi.Model.load(os.path.join(WINDING, "model.toml"))
log = fdi.simulate(model, scenario).log
e = fdi.estimate(spec, log)
print(f"{e.samples} samples, method {e.method}, sets {e.sets}")
for ev in e.events:
    print(f"  t = {ev.time:5.1f} s  {ev.kind:9s} {' '.join(ev.faults)}")
print("final decision", {f: d for f, d in e.indicators["decision"].items() if d != "no_fault"})
detected = [ev.time for ev in e.events if ev.kind == "detected"]
assert detected and detected[0] >= 30.0, "nothing detected before the bias at 30 s"
assert any(ev.kind == "isolated" and ev.faults == ["Omega2"] for ev in e.events), "Omega2 isolated"

t = e.trace["time"]
columns = {f"F_m {f}": e.trace["Fm"][:, n] * np.asarray(e.trace["detected"]) for n, f in enumerate(e.faults)}
columns.update({f"u {s}": e.trace["degree_of_variation"][:, h] for h, s in enumerate(e.sets)})
svg = os.path.join(OUT, "winding_estimation.svg")
fdi.plot_traces(svg, t, columns, title="winding: indicators F_m and degrees of variation (Omega2 bias from 30 s)",
                panel_height=55)
print("wrote", svg)
