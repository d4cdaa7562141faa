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
The design thresholded with fdi thresholds' default (the low-pass evaluation filter) must report
under "filtered" the RMS and the delay to 90 % of the filter recomputed here on the trace's signed
f_hat (unit DC gain), a delay after the raw one. Then `fdi evaluate MODEL --scenario SCENARIO --runs 2
--json` (simulated runs) must carry the summary keys. Exit 1 with the reason on the first failure.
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


def delay90(t, v, start, end, size):
    """The first sample at or after start with (v - v before the step) / size >= 0.9, minus start."""
    before = 0.0
    for x, a in zip(t, v):
        if x < start - tol(start):
            before = a if math.isfinite(a) else before
            continue
        if x > end + tol(end):
            break
        if math.isfinite(a) and (a - before) / size >= 0.9:
            return x - start
    return None


def same_delay(reported, delay, what):
    """fdi evaluate's one-step delay90 summary of one run equals the recomputed delay (None: not reached)."""
    (d,) = reported
    if delay is None:
        if d["mean"] is not None or d["not_reached"] != 1:
            sys.exit(f"{what}: fdi evaluate {d}, recomputed: not reached")
    elif d["mean"] is None or abs(d["mean"] - delay) > 1e-9 * max(1.0, delay):
        sys.exit(f"{what}: fdi evaluate {d}, recomputed {delay}")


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
    delay = delay90(t, fh, start, end, size)

    (r,) = [x for x in ev["reconstruction"] if x["fault"] == name]
    close(r["rms_mean"], rms, "rms")
    close(r["rms_max"], rms, "rms_max (one run)")
    close(r["max_abs"], mx, "max_abs")
    same_delay(r["delay90"], delay, "delay90")

    mid = 0.5 * (start + end)
    on = [a for x, a in zip(t, fh) if mid <= x <= end]
    off = [a for x, a, b in zip(t, fh, f) if b == 0.0 and not (start <= x <= end + 2.0)]
    m_on, m_off = sum(on) / len(on), sum(off) / len(off)
    if abs(m_on - size) > 0.1 * abs(size) or abs(m_off) > 0.1 * abs(size):
        sys.exit(f"f_hat mean {m_on:.4g} during the step (size {size}), {m_off:.4g} fault-free: not a reconstruction")

    # The filtered estimate of a design thresholded with the default (the low-pass evaluation filter,
    # unit DC gain): the filter recomputed here on the signed f_hat of the same log's trace.
    thr, trace2 = f"{out}/recon_obs_thr.json", f"{out}/recon_trace_thr.csv"
    run([fdi, "thresholds", design, model, "--scenario", scen, "--runs", "20", "-o", thr], parse=False)
    with open(thr) as fh_:
        ev_ = json.load(fh_)["observers"][0]["evaluation"]
    if ev_["kind"] != "filter":
        sys.exit(f"{thr}: the default evaluation is {ev_}, not the low-pass filter")
    a_, b_, g_ = ev_["alpha"], ev_["beta"], ev_["gamma"]
    run([fdi, "replay", thr, log, "-o", trace2], parse=False)
    with open(trace2) as f2:
        rows2 = list(csv.reader(f2))
    c2 = rows2[0].index(head[cols[0]])
    ts_ = t[1] - t[0]
    phi, psi = math.exp(-g_ * ts_), -math.expm1(-g_ * ts_) / g_ * b_
    xi, ff_ = 0.0, []
    for r2 in rows2[1:]:
        v = float(r2[c2])
        ff_.append((xi + a_ * v) / (a_ + b_ / g_))
        xi = phi * xi + psi * v
    e2 = [a - b for a, b in zip(ff_, f)]
    rms2 = math.sqrt(sum(x * x for x in e2) / len(e2))
    delay2 = delay90(t, ff_, start, end, size)
    ev2 = run([fdi, "evaluate", thr, "--logs", log, "--labels", scen, "--json"])
    (r2,) = [x for x in ev2["reconstruction"] if x["fault"] == name]
    fl = r2.get("filtered")
    if fl is None or abs(fl["gamma"] - g_) > 1e-15 * g_:
        sys.exit(f"fdi evaluate of the thresholded design: no 'filtered' of gamma {g_}: {r2}")
    close(fl["rms_mean"], rms2, "filtered rms")
    same_delay(fl["delay90"], delay2, "filtered delay90")
    if delay2 is not None and delay is not None and not delay2 > delay:
        sys.exit(f"filtered delay90 {delay2} not after the raw one {delay}: the filter has no lag?")

    mc = run([fdi, "evaluate", design, model, "--scenario", scen, "--runs", "2", "--json"])
    (s,) = mc["reconstruction"]
    if s["runs"] != 2 or not all(k in s for k in ("rms_mean", "rms_max", "max_abs", "delay90")):
        sys.exit(f"simulated runs: reconstruction summary {s}")
    print(f"{r['estimate']}: RMS {rms:.4g}, max |e| {mx:.4g}, delay to 90 % {delay} s; mean f_hat {m_on:.4g} "
          f"on the step (size {size}), {m_off:.3g} fault-free; 2 simulated runs: RMS mean {s['rms_mean']:.4g}; "
          f"filtered (gamma {g_:.4g}): RMS {rms2:.4g}, delay to 90 % {delay2} s")


if __name__ == "__main__":
    main()
