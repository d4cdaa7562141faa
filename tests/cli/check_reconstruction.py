#!/usr/bin/env python3
"""fdi evaluate's reconstruction error of an observer design (issue 23 item 2), recomputed here.

usage: check_reconstruction.py FDI MODEL SCENARIO OUTDIR

Designs the sensor-fault reconstruction observer of MODEL (fdi reconstruct), simulates SCENARIO
(one step fault, closed loop) and replays it into a trace, then runs
`fdi evaluate --logs LOG --labels SCENARIO --json`. From the trace's f_hat column and the
scenario's fault as written in the TOML (read with tomllib, not by the project), this script
computes e = f_hat - f: its RMS and max |e|, and the delay to 90 % of the step (the first sample
at or after the start with (f_hat - f_hat before the step) / size >= 0.9), and asserts that
fdi evaluate reports the same (relative 1e-9, the delay to the sample). It also asserts what a
reconstruction must do: the mean of f_hat over the second half of the step equals the fault size
within 10 %, and the mean over the fault-free samples is within 10 % of the size from 0.
Then `fdi evaluate MODEL --scenario SCENARIO --runs 2 --json` (simulated runs) must carry the
summary keys. Exit 1 with the reason on the first failure.
"""
import csv
import json
import math
import subprocess
import sys
import tomllib


def run(cmd, parse=True):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    return json.loads(p.stdout) if parse else p.stdout


def tol(t):
    return 1e-9 * max(1.0, abs(t))


def close(a, b, what):
    if not abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-300):
        sys.exit(f"{what}: fdi evaluate {a!r}, recomputed {b!r}")


def main():
    fdi, model, scen, out = sys.argv[1:5]
    design, log, trace = f"{out}/recon_obs.json", f"{out}/recon_log.csv", f"{out}/recon_trace.csv"
    run([fdi, "reconstruct", model, "-o", design], parse=False)
    run([fdi, "simulate", model, "--scenario", scen, "-o", log], parse=False)
    run([fdi, "replay", design, log, "-o", trace], parse=False)
    ev = run([fdi, "evaluate", design, "--logs", log, "--labels", scen, "--json"])

    with open(scen, "rb") as f:
        sc = tomllib.load(f)
    (fault,) = sc["faults"]
    if fault["shape"] != "step":
        sys.exit(f"{scen}: expected one step fault")
    name, size, start, end = fault["name"], fault["size"], fault["start"], fault["end"]
    with open(trace) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = [i for i, h in enumerate(head) if h.endswith("." + name) and "_" not in h.split(".")[0]]
    if len(cols) != 1:
        sys.exit(f"{trace}: expected one f_hat column for {name}, found {[head[i] for i in cols]}")
    t = [float(r[0]) for r in rows[1:]]
    fh = [float(r[cols[0]]) for r in rows[1:]]
    f = [size if start - tol(start) <= x <= end + tol(end) else 0.0 for x in t]
    e = [a - b for a, b in zip(fh, f) if math.isfinite(a)]
    rms, mx = math.sqrt(sum(x * x for x in e) / len(e)), max(abs(x) for x in e)
    before, delay = 0.0, None
    for x, a in zip(t, fh):
        if x < start - tol(start):
            before = a if math.isfinite(a) else before
            continue
        if x > end + tol(end):
            break
        if math.isfinite(a) and (a - before) / size >= 0.9:
            delay = x - start
            break

    (r,) = [x for x in ev["reconstruction"] if x["fault"] == name]
    close(r["rms_mean"], rms, "rms")
    close(r["rms_max"], rms, "rms_max (one run)")
    close(r["max_abs"], mx, "max_abs")
    (d,) = r["delay90"]
    if delay is None:
        if d["mean"] is not None or d["not_reached"] != 1:
            sys.exit(f"delay90: fdi evaluate {d}, recomputed: not reached")
    elif d["mean"] is None or abs(d["mean"] - delay) > 1e-9 * max(1.0, delay):
        sys.exit(f"delay90: fdi evaluate {d}, recomputed {delay}")

    mid = 0.5 * (start + end)
    on = [a for x, a in zip(t, fh) if mid <= x <= end]
    off = [a for x, a, b in zip(t, fh, f) if b == 0.0 and not (start <= x <= end + 2.0)]
    m_on, m_off = sum(on) / len(on), sum(off) / len(off)
    if abs(m_on - size) > 0.1 * abs(size) or abs(m_off) > 0.1 * abs(size):
        sys.exit(f"f_hat mean {m_on:.4g} during the step (size {size}), {m_off:.4g} fault-free: not a reconstruction")

    mc = run([fdi, "evaluate", design, model, "--scenario", scen, "--runs", "2", "--json"])
    (s,) = mc["reconstruction"]
    if s["runs"] != 2 or not all(k in s for k in ("rms_mean", "rms_max", "max_abs", "delay90")):
        sys.exit(f"simulated runs: reconstruction summary {s}")
    print(f"{r['estimate']}: RMS {rms:.4g}, max |e| {mx:.4g}, delay to 90 % {delay} s; mean f_hat {m_on:.4g} "
          f"on the step (size {size}), {m_off:.3g} fault-free; 2 simulated runs: RMS mean {s['rms_mean']:.4g}")


if __name__ == "__main__":
    main()
