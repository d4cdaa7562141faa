#!/usr/bin/env python3
"""Issue 22 acceptance table (ROBUST_LMI.md of designs/vehicle and designs/wheel_drive).

For one plant directory (model.toml, scenario.toml, scenario_faultfree.toml if present) it runs the
fdi binary only, and prints a markdown section:
  * the robust LMI filter over the parameter box, with the dynamic reference (--reference exact) and
    with the static one: gamma_guaranteed (certified for every point of the box), the sampled worst
    case of the same map and the worst found by fdi select's NLopt box search on it, ||Mr||;
  * the nominal exact design (fdi design, candidate of `fdi select` with every fault in its
    signature and least order) and the most robust nullspace candidate (rank 1 of `fdi select`):
    their sampled gamma (NLopt search over the box) as it is, and relative to their largest fault
    gain ||R_fj||_inf, the scale of the robust filter's gamma_ud (whose reference has ||Mr||_inf = 1);
  * detection of the plant's fault scenario: thresholds from 100 fault-free Monte Carlo runs with
    the parameters drawn over the box (`fdi thresholds`, the scenario's parameters = "random"), then
    100 runs of scenario.toml (`fdi evaluate`): per fault detected/100 and mean delay, false-alarm
    runs and alarms;
  * the bench line: vertices, SDP size (unknowns, LMI blocks) and the time of `fdi sdp` against CSDP
    (/usr/bin/csdp) on the same SDPA file written by `fdi design --sdpa`.

usage: python3 designs/vehicle/robust_lmi_table.py designs/vehicle [path/to/fdi] > designs/vehicle/ROBUST_LMI.md
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    plant = sys.argv[1].rstrip("/")
    fdi = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "tools", "fdi", "fdi")
    model = os.path.join(plant, "model.toml")
    scen = os.path.join(plant, "scenario.toml")
    ff = os.path.join(plant, "scenario_faultfree.toml")
    if not os.path.exists(ff):
        ff = scen  # fdi thresholds ignores the scenario's faults
    ts = re.search(r"^ts\s*=\s*([0-9.eE+-]+)", open(scen).read(), re.M).group(1)
    tmp = tempfile.mkdtemp()
    out = []

    def run(args, timeout=900):
        t0 = time.time()
        p = subprocess.run([fdi] + args, capture_output=True, text=True, timeout=timeout)
        return p, time.time() - t0

    def detection(design):
        thr = os.path.join(tmp, "thr_" + os.path.basename(design))
        p, _ = run(["thresholds", design, model, "--scenario", ff, "--runs", "100", "--threads", "2", "-o", thr])
        if p.returncode != 0:
            return "thresholds failed: " + (p.stderr.strip().splitlines() or ["?"])[-1]
        p, _ = run(["evaluate", thr, model, "--scenario", scen, "--runs", "100", "--threads", "2", "--json"])
        if p.returncode != 0:
            return "evaluate failed: " + (p.stderr.strip().splitlines() or ["?"])[-1]
        e = json.loads(p.stdout)
        per = {}
        for o in e["outcomes"]:
            d = per.setdefault(o["fault"], [0, 0, []])
            d[0] += 1
            if o["detected"]:
                d[1] += 1
                d[2].append(o["delay"])
        parts = []
        for f, (n, k, dl) in per.items():
            parts.append("%s %d/%d%s" % (f, k, n, (", delay %.3g s" % (sum(dl) / len(dl))) if dl else ""))
        return "; ".join(parts) + "; false alarms: %d runs, %d alarms" % (e["false_alarm_runs"], e["false_alarms"])

    out.append("| design | gamma_guaranteed (box) | sampled worst (same map) | relative to its fault gain | detection (100 runs, thresholds from 100 runs over the box) |")
    out.append("|---|---|---|---|---|")
    bench = []
    for label, extra in (("robust LMI, `--reference exact`", ["--reference", "exact"]), ("robust LMI, static Mr", [])):
        d = os.path.join(tmp, "robust%d.json" % len(bench))
        sdpa = os.path.join(tmp, "robust%d.dat-s" % len(bench))
        p, t = run(["design", model, "--method", "robust-lmi", *extra, "--ts", ts, "-o", d, "--json", "--sdpa", sdpa])
        bench.append((label, sdpa, t, p))
        if p.returncode != 0:
            msg = (p.stderr.strip().splitlines() or ["?"])[-1]
            out.append("| %s | none (exit %d: %s) | | | |" % (label, p.returncode, msg[:700].replace("|", "/")))
            continue
        g = json.loads(p.stdout)["generators"][0]
        rel = "gamma_ud %.4g, gamma_f %.4g, ||Mr|| %.4g" % (g["gamma_ud"], g["gamma_f"], g["reference_norm"])
        worst = "%.6g; NLopt search %.6g (%d evaluations)" % (
            g["gamma_sampled_max"], g["gamma_worst_found"], g["gamma_worst_evaluations"])
        out.append("| %s (order %d, %d vertices) | %.6g | %s | %s | %s |" % (
            label, g["order"], g["vertices"], g["gamma_guaranteed"], worst, rel, detection(d)))

    sel = os.path.join(tmp, "select.json")
    p, _ = run(["select", model, "-o", sel, "--json", "--threads", "2"])
    if p.returncode == 0:
        s = json.loads(p.stdout)
        cands = s["candidates"]
        full = [c for c in cands if all(c["signature"]) and c.get("status", "solved").startswith("solved")]
        nominal = min(full, key=lambda c: (c["order"], c["index"])) if full else None
        best = next(c for c in cands if c["index"] == s["ranking"][0])
        nom = os.path.join(tmp, "nominal.json")
        q, _ = run(["design", model, "--ts", ts, "-o", nom])
        nominal_detection = detection(nom) if q.returncode == 0 else "fdi design failed"
        for label, c in (("nominal exact design (all faults, least order)", nominal), ("most robust nullspace candidate (rank 1)", best)):
            if c is None:
                out.append("| %s | - | no candidate detects every fault | | |" % label)
                continue
            gmax = max(c["fault_gain_hinf"]) if c["fault_gain_hinf"] else float("nan")
            out.append("| %s: candidate %d, order %d, signature %s | - (no guarantee) | %.6g | %.4g (max fault gain %.4g) | %s |" % (
                label, c["index"], c["order"], "".join("1" if b else "." for b in c["signature"]), c["gamma"],
                c["gamma"] / gmax, gmax, "see the selection below" if c is best else "`fdi design`: " + nominal_detection))
        out.append("| `fdi select` selection (%d generators) | - | - | - | %s |" % (len(s["selected"]), detection(sel)))
    else:
        out.append("| `fdi select` | failed: %s | | | |" % (p.stderr.strip().splitlines() or ["?"])[-1])

    out.append("")
    out.append("Bench (one run on the reference machine; `fdi sdp` is the project's barrier solver on the SDPA file of")
    out.append("`fdi design --sdpa`, CSDP %s on the same file):" % (shutil.which("csdp") or "not installed"))
    out.append("")
    out.append("| design | vertices | SDP: unknowns, LMI blocks | fdi design wall [s] | fdi sdp [s] | CSDP [s] | ratio fdi sdp / CSDP |")
    out.append("|---|---|---|---|---|---|---|")
    for label, sdpa, t, p in bench:
        if not os.path.exists(sdpa):
            out.append("| %s | - | no SDPA file | %.2f | | | |" % (label, t))
            continue
        lines = [l for l in open(sdpa) if not l.startswith(("*", '"'))]
        m, nb, sizes = lines[0].split()[0], lines[1].split()[0], lines[2].split()
        try:
            vert = json.loads(p.stdout)["generators"][0]["vertices"]
        except (ValueError, KeyError, IndexError):
            vert = "-"
        q, ts_sdp = run(["sdp", sdpa, "--json"])
        try:
            fdi_status = json.loads(q.stdout)["status"]
        except (ValueError, KeyError):
            fdi_status = "exit %d" % q.returncode
        t_csdp, csdp_verdict = float("nan"), "-"
        if shutil.which("csdp"):
            t0 = time.time()
            c = subprocess.run(["csdp", sdpa, os.path.join(tmp, "sol")], capture_output=True, text=True, timeout=900)
            t_csdp = time.time() - t0
            v = [l for l in c.stdout.splitlines() if l.startswith(("Success", "Partial", "Failure"))]
            csdp_verdict = v[0] if v else "exit %d" % c.returncode
        blocks = "%s blocks, largest %d" % (nb, max(abs(int(x)) for x in sizes if x.lstrip("-").isdigit()))
        out.append("| %s | %s | %s unknowns, %s | %.2f | %.2f (%s) | %.2f (%s) | %.2f |" % (
            label, vert, m, blocks, t, ts_sdp, fdi_status, t_csdp, csdp_verdict, ts_sdp / t_csdp if t_csdp > 0 else float("nan")))
    shutil.rmtree(tmp)
    print("\n".join(out))


if __name__ == "__main__":
    main()
