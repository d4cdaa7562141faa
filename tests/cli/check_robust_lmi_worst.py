#!/usr/bin/env python3
"""The worst case found by fdi select's box search never exceeds the robust LMI's guarantee (issue 22 item 4).

usage: check_robust_lmi_worst.py FDI OUTDIR CASE [CASE ...]
  CASE = MODEL[@OPTION@OPTION...] (options of `fdi design --method robust-lmi`, e.g. "m.toml@--reference@exact")

For each case, `fdi design MODEL --method robust-lmi OPTIONS --json` reports gamma_guaranteed (certified
at every vertex: a bound of ||(u, d, w, f) -> r - Mr f||_inf over the whole box), gamma_sampled_max (the
nominal point, the corners and 200 seeded points) and gamma_worst_found (NLopt DIRECT-L + BOBYQA over the
box on the same map, started from the worst sampled point), with its evaluation count and point. Required:
gamma_sampled_max <= gamma_worst_found <= gamma_guaranteed (1 + 1e-6), the point inside the model's box
(its [parameters] min/max, read here with tomllib), at least one evaluation, and the provenance of the
written file holding the same gamma_worst_found. Exit 1 naming the case and the numbers when one does not
hold.
"""
import json
import os
import subprocess
import sys
import tomllib


def design(fdi, outdir, case, k):
    model, *opts = case.split("@")
    out = os.path.join(outdir, "robust_lmi_worst_%d.json" % k)
    if os.path.exists(out):
        os.remove(out)
    cmd = [fdi, "design", model, "--method", "robust-lmi", *opts, "-o", out, "--json"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    with open(out) as f:
        prov = json.load(f)["provenance"]["robust_lmi"]
    return json.loads(p.stdout), prov


def main():
    fdi, outdir, cases = sys.argv[1], sys.argv[2], sys.argv[3:]
    if not cases:
        sys.exit("no case")
    os.makedirs(outdir, exist_ok=True)  # one directory per test: the tests run in parallel
    bad = []
    for k, case in enumerate(cases):
        summary, prov = design(fdi, outdir, case, k)
        g = summary["generators"][0]
        guaranteed, sampled, worst = g["gamma_guaranteed"], g["gamma_sampled_max"], g["gamma_worst_found"]
        n = g["gamma_worst_evaluations"]
        line = (f"{case}: gamma_guaranteed {guaranteed:.10g}, gamma_worst_found {worst:.10g} ({n} evaluations at "
                f"{g['gamma_worst_parameters']}), gamma_sampled_max {sampled:.10g}")
        print(line)
        if not (sampled <= worst <= guaranteed * (1 + 1e-6)):
            bad.append(line + ": not gamma_sampled_max <= gamma_worst_found <= gamma_guaranteed (1 + 1e-6)")
        if n < 1 or not g["gamma_worst_parameters"]:
            bad.append(line + ": no evaluation or no point")
        with open(case.split("@")[0], "rb") as f:
            box = tomllib.load(f).get("parameters", {})
        for name, value in g["gamma_worst_parameters"].items():
            b = box.get(name, {})
            if not (isinstance(b, dict) and b.get("min", value) <= value <= b.get("max", value)):
                bad.append(line + f": {name} = {value} outside the box {b}")
        if prov.get("gamma_worst_found") != worst:
            bad.append(line + f": provenance gamma_worst_found {prov.get('gamma_worst_found')}")
    if bad:
        sys.exit("\n".join(bad))


if __name__ == "__main__":
    main()
