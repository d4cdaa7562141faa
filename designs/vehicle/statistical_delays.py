#!/usr/bin/env python3
"""The delay table of STATISTICAL.md (issue 19): chi-square, CUSUM and GLR tests on the whitened Kalman
innovation of the vehicle at one false-alarm level, and the evaluation-filter bank of SELECTION.md's
current recipe, on the same runs. Standard library only; runs the fdi binary given.

Usage: python3 designs/vehicle/statistical_delays.py FDI OUTDIR [--P 1e-4] [--no-filter]
Prints the markdown table (and the commands it ran, with --verbose)."""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "model.toml")
FAULTY = os.path.join(HERE, "scenario_statistical.toml")
FREE = os.path.join(HERE, "scenario_faultfree_statistical.toml")
FREE_RANDOM = os.path.join(HERE, "scenario_faultfree.toml")
TESTS = ["chi2:1", "chi2:10", "cusum:1", "cusum:0.5", "glr:20", "glr:50"]
# The GLR of a fault's signature (glr:W:step:F: its profile through the innovation needs the model).
SIGNATURE_TESTS = ["glr:50:step:f_r", "glr:50:step:f_TML"]


def run(cmd, verbose):
    if verbose:
        print("$ " + " ".join(cmd), file=sys.stderr)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return out


def evaluate(fdi, design, scenario, runs, verbose, model=MODEL):
    return json.loads(run([fdi, "evaluate", design, model, "--scenario", scenario, "--runs", str(runs), "--seed", "1001",
                           "--json"], verbose))


def delays(ev, fault):
    d = [o["delay"] for o in ev["outcomes"] if o["fault"] == fault and o["detected"]]
    n = len([o for o in ev["outcomes"] if o["fault"] == fault])
    if not d:
        return f"0/{n} | - | -"
    return f"{len(d)}/{n} | {sum(d) / len(d):.3f} | {max(d):.2f}"


def rate(ev):
    lo, hi = ev.get("false_alarm_rate_ci99", [0, 0])
    return f"{ev['false_alarms']} in {ev['fault_free_time']:.0f} s: {ev['false_alarm_rate']:.3g} [{lo:.2g}, {hi:.2g}]"


def scored_row(label, fdi, design, model, faulty, free, free_random, faults, verbose):
    """One table row after the label and threshold columns' text `label`: false alarms on 40 fault-free nominal runs
    (`free`), per fault in `faults` the detections and delays on 20 runs of `faulty`, the false-alarm rate on 20
    fault-free runs of `free_random` (parameters random in their box)."""
    f = evaluate(fdi, design, free, 40, verbose, model)
    faulty_ev = evaluate(fdi, design, faulty, 20, verbose, model)
    randomized = evaluate(fdi, design, free_random, 20, verbose, model)
    cells = " | ".join(delays(faulty_ev, name) for name in faults)
    return f"| {label(f)} | {rate(f)} | {cells} | {randomized['false_alarm_rate']:.3g} |"


def kalman_rows(fdi, outdir, model, faulty, free, free_random, faults, tests, p, verbose):
    """fdi design --method kalman with the noise of `faulty`, then per test of `tests` its threshold from theory at
    the false-alarm probability p per sample, scored by scored_row."""
    kalman = os.path.join(outdir, "kalman.json")
    run([fdi, "design", model, "--method", "kalman", "--noise-from", faulty, "-o", kalman], verbose)
    rows = []
    for t in tests:
        d = os.path.join(outdir, "kalman_" + t.replace(":", "_") + ".json")
        signature = [model] if t.count(":") > 1 else []  # glr:W:step:F reads the plant
        th = json.loads(run([fdi, "thresholds", kalman] + signature + ["--evaluation", t, "--false-alarm", repr(p), "-o", d,
                             "--json"], verbose))
        extra = f" (ARL {th['delay_samples'][0]:.1f} samples for a change of nu)" if "delay_samples" in th else ""
        rows.append(scored_row(lambda ev, t=t, extra=extra, th=th:
                               f"`{t}`{extra} | {th['thresholds'][0]:.4g} | {ev['theory']['false_alarm_rate']:.3g}",
                               fdi, d, model, faulty, free, free_random, faults, verbose))
    return rows


def header(faults):
    cells = " | ".join(f"{name} detected | mean delay [s] | max [s]" for name in faults)
    return ("| test | threshold | theory [1/s] | false alarms, nominal (40 runs): rate [1/s] [99 %] | " + cells +
            " | false alarms/s, random parameters |\n|" + "---|" * (5 + 3 * len(faults)))


def parser():
    """The arguments every table script takes: FDI, OUTDIR, --P, --verbose."""
    ap = argparse.ArgumentParser()
    ap.add_argument("fdi")
    ap.add_argument("outdir")
    ap.add_argument("--P", type=float, default=1e-4, help="false-alarm probability per sample (default 1e-4)")
    ap.add_argument("--verbose", action="store_true")
    return ap


def main():
    ap = parser()
    ap.add_argument("--no-filter", action="store_true", help="leave out the evaluation-filter bank (fdi select: slower)")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    fdi, v = os.path.abspath(a.fdi), a.verbose
    rows = kalman_rows(fdi, a.outdir, MODEL, FAULTY, FREE, FREE_RANDOM, ["f_r", "f_TML"], TESTS + SIGNATURE_TESTS, a.P, v)
    if not a.no_filter:
        d = os.path.join(a.outdir, "D.json")
        t = os.path.join(a.outdir, "T.json")
        run([fdi, "select", MODEL, "--output-scale", "0.0872665,0.4,4,4", "--sdeg", "-5", "--rank", "noise-margin",
             "--noise-from", os.path.join(HERE, "scenario.toml"), "--threads", "2", "-o", d], v)
        run([fdi, "thresholds", d, MODEL, "--scenario", FREE_RANDOM, "--runs", "200", "--false-alarm", "0.001",
             "--evaluation", "filter:0,1,3", "--decision", "hamming", "--hold", "0.2", "--isolation-delay", "0.4", "-o", t], v)
        rows.append(scored_row(lambda ev: "evaluation filter bank (SELECTION.md recipe, 8 rows) | Monte Carlo | -",
                               fdi, t, MODEL, FAULTY, FREE, FREE_RANDOM, ["f_r", "f_TML"], v))
    print(f"P = {a.P:g} per sample and row (ts = 0.01 s: theory {a.P / 0.01:g} alarms/s for the one row)\n")
    print(header(["f_r", "f_TML"]))
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
