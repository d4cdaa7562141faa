#!/usr/bin/env python3
"""One detection per fault episode of a reconstruction with fdi thresholds' default (issue 23 item 2).

usage: check_one_detection.py FDI OUTDIR RUNS MODEL SCENARIO [--observer-ts TS]

Designs the sensor-fault reconstruction observer of MODEL (fdi reconstruct, at --observer-ts when
given), sets its thresholds with `fdi thresholds` and no evaluation option (20 fault-free runs of
SCENARIO), and asserts that
  * the design's observer evaluation became the low-pass filter (thresholds --json
    "observer_evaluation", the file's "kind": "filter");
  * in RUNS simulated runs of SCENARIO (seeds after the thresholds' ones), every fault episode of
    the scenario (read from the TOML with tomllib, not by the project) has exactly one detection
    onset in [start, end], and there is no onset outside the episodes;
  * in RUNS fault-free runs (--no-faults) there is no detection at all;
  * with `--evaluation design` (the raw |f_hat|, the old default) the first faulty run does not have
    one onset per episode (it flickers, or misses the fault under thresholds set on the raw noise):
    what the default changes, so that this check can fail.
Exit 1 with the reason on the first failure.
"""
import json
import subprocess
import sys
import tomllib


def run(cmd, parse=True):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    return json.loads(p.stdout) if parse else p.stdout


def onsets(fdi, design, log):
    return [e["time"] for e in run([fdi, "replay", design, log, "--json"])["events"] if e["kind"] == "detected"]


def main():
    fdi, out, runs, model, scen = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
    extra = sys.argv[6:]
    tag = scen.rsplit("/", 1)[-1].removesuffix(".toml")
    with open(scen, "rb") as f:
        sc = tomllib.load(f)
    seed, ts = sc.get("seed", 1), sc["ts"]
    episodes = [(f["start"], min(f.get("end", sc["duration"]), sc["duration"])) for f in sc.get("faults", [])]
    if not episodes:
        sys.exit(f"{scen}: no fault episode to check")
    obs, thr = f"{out}/{tag}_obs.json", f"{out}/{tag}_obs_thr.json"
    cmd = [fdi, "reconstruct", model, "-o", obs]
    if extra[:1] == ["--observer-ts"]:
        cmd += ["--ts", extra[1]]
    run(cmd, parse=False)
    th = run([fdi, "thresholds", obs, model, "--scenario", scen, "--runs", "20", "--json", "-o", thr])
    if not th.get("observer_evaluation"):
        sys.exit(f"fdi thresholds: no observer_evaluation in {th}")
    with open(thr) as f:
        d = json.load(f)
    if any(o["evaluation"]["kind"] != "filter" for o in d["observers"]):
        sys.exit(f"{thr}: an observer's evaluation is not the filter: {[o['evaluation'] for o in d['observers']]}")
    eps = 0.5 * ts
    report = []
    for r in range(runs):
        log = f"{out}/{tag}_faulty{r}.csv"
        run([fdi, "simulate", model, "--scenario", scen, "--seed", str(seed + 1000 + r), "-o", log], parse=False)
        t = onsets(fdi, thr, log)
        per = [sum(1 for x in t if a - eps <= x <= b + eps) for a, b in episodes]
        outside = [x for x in t if not any(a - eps <= x <= b + eps for a, b in episodes)]
        if per != [1] * len(episodes) or outside:
            sys.exit(f"run {r}: detection onsets {t}: per episode {per} (expected one each), outside {outside}")
        report.append(t[0])
        ff = f"{out}/{tag}_faultfree{r}.csv"
        run([fdi, "simulate", model, "--scenario", scen, "--seed", str(seed + 2000 + r), "--no-faults", "-o", ff],
            parse=False)
        t = onsets(fdi, thr, ff)
        if t:
            sys.exit(f"fault-free run {r}: false alarms at {t}")
    raw = f"{out}/{tag}_obs_raw.json"
    run([fdi, "thresholds", obs, model, "--scenario", scen, "--runs", "20", "--evaluation", "design", "-o", raw],
        parse=False)
    t = onsets(fdi, raw, f"{out}/{tag}_faulty0.csv")
    per = [sum(1 for x in t if a - eps <= x <= b + eps) for a, b in episodes]
    if per == [1] * len(episodes):
        sys.exit(f"--evaluation design: onsets {t}, per episode {per}: the raw |f_hat| gives one detection too")
    gamma = th["observer_evaluation"][0]["gamma"]
    print(f"{tag}: filter gamma {gamma:.4g} 1/s; {runs} faulty runs: one detection per episode (first at "
          f"{min(report):.4g}..{max(report):.4g} s); {runs} fault-free runs: no alarm; raw |f_hat|: {per} onsets per episode")


if __name__ == "__main__":
    main()
