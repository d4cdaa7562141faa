#!/usr/bin/env python3
"""The exported minimal bank replays like the separate generators (issue 17 item 3).

On the Yuan et al. plant (data/yuan): `fdi design --spec --sdeg -5 --ts 0.01` writes the 18
generators (orders summing to 32) and, with --minimal-bank, the same bank as rows of its one
shared realization of order 6. Both get thresholds by `fdi thresholds` (20 fault-free runs of the
scenario: the engine reads and writes the shared realization), then on one simulated log with
faults f3 and f7 (data/yuan/scenario.toml):
  - the thresholds agree to 1e-9 relative, and the file really holds one realization of order 6
    (no generator with matrices of its own);
  - `fdi replay -o TRACE`: every residual and evaluated value of the minimal bank equals the
    separate generators' to 1e-9 relative to the largest |r|, and the events (times and faults) are
    the same, at least one isolation among them;
  - the C ABI (fdi_runtime_example, plain C99 over fdi_design_load / fdi_step) prints the same
    events for both files.
Usage: check_minimal_bank_replay.py FDI C_EXAMPLE MODEL SPEC SCENARIO OUTDIR.  Exit 0 on agreement,
1 naming the first difference."""
import csv
import json
import os
import subprocess
import sys


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {out.returncode}: {out.stderr.strip()}")
    return out.stdout


def trace(path):
    with open(path, encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) if x not in ("", "nan") else float("nan") for x in r] for r in rows[1:]]


def main() -> int:
    fdi, example, model, spec, scenario, out = sys.argv[1:7]
    os.makedirs(out, exist_ok=True)
    p = lambda n: os.path.join(out, n)
    base = [fdi, "design", model, "--spec", spec, "--sdeg", "-5", "--ts", "0.01"]
    run(base + ["-o", p("yuan_sep.json")])
    run(base + ["--minimal-bank", "-o", p("yuan_min.json")])
    run([fdi, "simulate", model, "--scenario", scenario, "-o", p("yuan_log.csv")])
    for k in ("sep", "min"):
        run([fdi, "thresholds", p(f"yuan_{k}.json"), model, "--scenario", scenario, "--runs", "20", "--threads", "1",
             "-o", p(f"yuan_{k}_thr.json")])
    with open(p("yuan_sep_thr.json"), encoding="utf-8") as f:
        sep = json.load(f)
    with open(p("yuan_min_thr.json"), encoding="utf-8") as f:
        mini = json.load(f)
    shared = mini.get("shared_realizations", [])
    if len(shared) != 1 or shared[0]["order"] != 6 or any("A" in g for g in mini["residual_generators"]):
        print(f"yuan_min_thr.json: not one shared realization of order 6: {[s.get('order') for s in shared]}")
        return 1
    if sum(g["order"] for g in sep["residual_generators"]) != 32:
        print("yuan_sep_thr.json: the generators' orders do not sum to 32")
        return 1
    for a, b in zip(sep["residual_generators"], mini["residual_generators"]):
        if abs(a["threshold"] - b["threshold"]) > 1e-9 * a["threshold"]:
            print(f"{a['name']}: threshold {a['threshold']} vs {b['threshold']}")
            return 1
    rep = {}
    for k in ("sep", "min"):
        rep[k] = json.loads(run([fdi, "replay", p(f"yuan_{k}_thr.json"), p("yuan_log.csv"), "--json",
                                 "-o", p(f"yuan_{k}_trace.csv")]))
    if rep["sep"]["events"] != rep["min"]["events"] or not any(e["kind"] == "isolated" for e in rep["sep"]["events"]):
        print(f"events differ (or no isolation): {rep['sep']['events']} vs {rep['min']['events']}")
        return 1
    ha, ta = trace(p("yuan_sep_trace.csv"))
    hb, tb = trace(p("yuan_min_trace.csv"))
    if ha != hb or len(ta) != len(tb):
        print("the traces have different columns or lengths")
        return 1
    cols = [i for i, n in enumerate(ha) if n.startswith("r") or n.startswith("J_")]
    scale = max(abs(r[i]) for r in ta for i in cols)
    worst = max(abs(x[i] - y[i]) for x, y in zip(ta, tb) for i in cols)
    if not worst <= 1e-9 * scale:
        print(f"residuals differ by {worst:.3g} (largest |r| {scale:.3g})")
        return 1
    c_sep = run([example, p("yuan_sep_thr.json"), p("yuan_log.csv")])
    c_min = run([example, p("yuan_min_thr.json"), p("yuan_log.csv")])
    if c_sep != c_min:
        print(f"C ABI events differ:\n{c_sep}\nvs\n{c_min}")
        return 1
    print(f"order 6 for 32: residuals equal to {worst:.2g} (largest |r| {scale:.3g}), "
          f"{len(rep['sep']['events'])} events the same; C ABI: {c_min.strip().splitlines()[-1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
