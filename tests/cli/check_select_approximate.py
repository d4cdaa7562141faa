#!/usr/bin/env python3
"""fdi select --method approximate and its chain (issue 15 item 5; CONTRACTS.md section 10).

usage: check_select_approximate.py FDI MODEL SCENARIO OUTDIR [NAME]

Runs `fdi select MODEL --method approximate --json`, then checks, by means that are not the
selection's own code:
  - the ranking: the ranked candidates in descending gap, equal gaps in ascending gamma;
  - every written generator against the plant evaluated here (NumPy, the model file's matrices
    and [[faults]] at the nominal parameters `fdi analyze --json` lists): at sampled frequencies
    R = Q [Gu Gd Gw Gf; I 0 0 0], the decoupled columns (u, d, the faults outside the signature)
    below 1e-8 ||Q(jw)|| ||[G; I](jw)||; for a standard design, Rw co-inner (||Rw Rw^H - I|| <= 1e-8)
    and the optimality of every detected fault column, |Rf_j(jw)|^2 = gf^H (gw gw^H)^-1 gf with
    gf, gw the fault and noise columns seen through a basis of the left nullspace of the
    decoupled columns at that frequency (the quantity does not depend on the basis, so this is
    the bound gap* of the issue computed independently), to 1e-8 relative to the column's peak; gap = beta (gamma_w 1);
    min_j of the grid maximum of |Rf_j| at most beta (1 + 1e-8) and within 1e-3 of it, and the same
    for the bound against gap_bound (a grid only bounds a supremum from below);
  - `fdi performance` on the written design gives the beta, gamma_w, gap its norms record;
  - `fdi thresholds` (20 fault-free runs), `fdi simulate` of SCENARIO, `fdi replay` (a detection
    after the first fault's start) and `fdi export-c` run on the file unchanged.
Exit 1 with the reason on the first failure; 77 (skipped) without NumPy.
"""
import json
import math
import subprocess
import sys
import tomllib

try:
    import numpy as np
except ImportError:
    sys.exit(77)

REL = 1e-8


def run(cmd, as_json=True):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    return json.loads(p.stdout) if as_json else p.stdout


def fail(msg):
    sys.exit("check_select_approximate: " + msg)


def plant(fdi, path):
    """The model's matrices at the nominal point, with the fault columns, as NumPy arrays."""
    an = run([fdi, "analyze", path, "--json"])
    env = {p["name"]: p["value"] for p in an["parameters"]}
    env.update(pi=math.pi, sqrt=math.sqrt, exp=math.exp, log=math.log, sin=math.sin, cos=math.cos,
               tan=math.tan, abs=abs)
    with open(path, "rb") as f:
        m = tomllib.load(f)
    n, outs, ins = len(m["states"]), m["outputs"], m["inputs"]
    mats = m.get("matrices", {})

    def mat(key, rows, cols):
        if key not in mats:
            return np.zeros((rows, cols))
        return np.array([[float(eval(str(e).replace("^", "**"), {"__builtins__": {}}, env)) if isinstance(e, str)
                          else float(e) for e in row] for row in mats[key]]).reshape(rows, cols)

    A = mat("A", n, n)
    C = mat("C", len(outs), n)
    B, D = {}, {}
    for g in ("u", "d", "w", "f"):
        k = len(ins.get(g, []))
        B[g], D[g] = mat("B" + g, n, k), mat("D" + g, len(outs), k)
    if "faults" in m:
        for j, ft in enumerate(m["faults"]):
            if "sensor" in ft:
                D["f"][outs.index(ft["sensor"]), j] = 1.0
            else:
                i = ins["u"].index(ft["actuator"])
                B["f"][:, j], D["f"][:, j] = B["u"][:, i], D["u"][:, i]
    return A, B, C, D, outs, ins


def response(A, B, C, D, s):
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D if A.shape[0] else D.astype(complex)


def main():
    fdi, model, scenario, out = sys.argv[1:5]
    name = sys.argv[5] if len(sys.argv) > 5 else "select_approx"
    design = f"{out}/{name}.json"
    sel = run([fdi, "select", model, "--method", "approximate", "-o", design, "--json"])
    if sel["options"].get("rank") != "gap" or "approximate" not in sel["options"]:
        fail(f"options do not record rank gap / approximate: {sel['options']}")
    cand = {c["index"]: c for c in sel["candidates"]}
    inf = float("inf")

    def gap_of(c):
        a = c["approximate"]
        return inf if a["gap_infinite"] else a["gap"]

    prev = None
    for k in sel["ranking"]:
        c = cand[k]
        key = (gap_of(c), c["gamma"] if c["gamma"] is not None else inf)
        if prev is not None and (key[0] > prev[0] or (key[0] == prev[0] and key[1] < prev[1])):
            fail(f"ranking not by descending gap, then ascending gamma, at candidate {k + 1}: {prev} then {key}")
        prev = key

    A, B, C, D, outs, ins = plant(fdi, model)
    faults = ins["f"]
    nu, ny = len(ins.get("u", [])), len(outs)
    reads = outs + ins.get("u", [])
    doc = json.load(open(design))
    gens = {g["name"]: g for g in doc["residual_generators"]}
    scale = max(1.0, np.abs(A).sum(axis=0).max()) if A.size else 1.0
    grid = [0.0] + list(scale * np.logspace(-4, 3, 400))
    if not sel["generators"]:
        fail("no generator selected")
    for sg in sel["generators"]:
        g = gens[sg["name"]]
        if g["approximate"]["status"] != sg["status"] or g["signature"] != sg["signature"]:
            fail(f"{sg['name']}: the design's approximate/status or signature differs from --json")
        for k in ("beta", "gamma_w", "gap"):
            v = g["norms"][k]
            if sg[k] is None or v is None or abs(v - sg[k]) > REL * abs(v):
                fail(f"{sg['name']}: norms.{k} {v} differs from --json {sg[k]}")
        Aq, Bq, Cq, Dq = (np.array(g[k], dtype=float).reshape(-1, len(g[k][0]) if g[k] and g[k][0] else 0)
                          for k in ("A", "B", "C", "D"))
        nr = g["outputs"] if isinstance(g["outputs"], int) else len(g["outputs"])
        Dq = Dq.reshape(nr, len(g["inputs"]))
        Bq = Bq.reshape(Aq.shape[0], len(g["inputs"]))
        Cq = Cq.reshape(nr, Aq.shape[0])
        sig = sg["signature"]
        det = [j for j, s in enumerate(sig) if s]
        off = [j for j, s in enumerate(sig) if not s]
        worst_dec = worst_coinner = worst_opt = 0.0
        s0 = (0.37 + 0.81j) * scale  # a generic point: the normal rank of the decoupled columns
        dec0 = np.hstack([np.vstack([response(A, B[gr], C, D[gr], s0), np.eye(nu) if gr == "u"
                                     else np.zeros((nu, B[gr].shape[1]))]) for gr in ("u", "d")] +
                         [np.vstack([response(A, B["f"], C, D["f"], s0), np.zeros((nu, B["f"].shape[1]))])[:, off]])
        nrank = np.linalg.matrix_rank(dec0, tol=1e-10 * max(np.linalg.norm(dec0, 2), 1.0))
        grid_beta, grid_bound, opt_diff = [0.0] * len(det), [0.0] * len(det), [0.0] * len(det)
        for w in grid:
            s = 1j * w
            cols = {gr: response(A, B[gr], C, D[gr], s) for gr in ("u", "d", "w", "f")}
            ext = {gr: np.vstack([cols[gr], np.eye(nu) if gr == "u" else np.zeros((nu, cols[gr].shape[1]))])
                   for gr in cols}
            qr = response(Aq, Bq, Cq, Dq, s)
            q = np.zeros((qr.shape[0], ny + nu), dtype=complex)  # Q on [y; u] in plant order
            for i, nm in enumerate(g["inputs"]):
                q[:, reads.index(nm)] = qr[:, i]
            dec = np.hstack([ext["u"], ext["d"], ext["f"][:, off]])
            Rdec = q @ dec
            worst_dec = max(worst_dec, np.linalg.norm(Rdec, 2) / max(np.linalg.norm(q, 2) * max(np.linalg.norm(dec, 2), 1.0), 1e-300))
            Rw = q @ ext["w"]
            Rf = q @ ext["f"]
            # The left nullspace of the decoupled columns at this frequency (SVD), of the normal
            # rank's dimension (far down a roll-off a column can fall below any rank tolerance).
            U, _, _ = np.linalg.svd(dec)
            N = U[:, nrank:].conj().T
            gw, gf = N @ ext["w"], N @ ext["f"]
            for a, j in enumerate(det):
                grid_beta[a] = max(grid_beta[a], np.linalg.norm(Rf[:, j]))
                if sg["kind"] == "standard":
                    bound2 = np.real(gf[:, j].conj() @ np.linalg.solve(gw @ gw.conj().T, gf[:, j]))
                    grid_bound[a] = max(grid_bound[a], math.sqrt(max(bound2, 0.0)))
                    if sg["rdim"] == sg["basis_rows"]:
                        opt_diff[a] = max(opt_diff[a], abs(np.linalg.norm(Rf[:, j]) ** 2 - bound2))
            if sg["kind"] == "standard":
                worst_coinner = max(worst_coinner, np.linalg.norm(Rw @ Rw.conj().T - np.eye(Rw.shape[0]), 2))
        # |Rf_j|^2 against the bound, relative to the column's peak (the values far down the
        # roll-off are rounding level of both).
        worst_opt = max((d / max(b * b, 1e-300) for d, b in zip(opt_diff, grid_bound)), default=0.0)
        if worst_dec > REL:
            fail(f"{sg['name']}: the decoupled columns reach the residual at {worst_dec:.3g} relative")
        beta = sg["beta"]
        if min(grid_beta) > beta * (1 + REL) or min(grid_beta) < beta * (1 - 1e-3):
            fail(f"{sg['name']}: min_j of the sampled max |Rf_j| does not match beta {beta}: {grid_beta}")
        if sg["kind"] == "standard":
            if worst_coinner > REL:
                fail(f"{sg['name']}: Rw is not co-inner at the samples: {worst_coinner:.3g}")
            if abs(sg["gamma_w"] - 1.0) > REL or abs(sg["gap"] - beta) > REL * beta:
                fail(f"{sg['name']}: standard design with gamma_w {sg['gamma_w']}, gap {sg['gap']}, beta {beta}")
            if sg["rdim"] == sg["basis_rows"]:
                if worst_opt > REL:
                    fail(f"{sg['name']}: |Rf_j|^2 differs from the bound gf^H (gw gw^H)^-1 gf by {worst_opt:.3g}")
                gb = min(grid_bound)
                if sg["gap_bound"] is None or gb > sg["gap_bound"] * (1 + REL) or gb < sg["gap_bound"] * (1 - 1e-3):
                    fail(f"{sg['name']}: the sampled bound {gb} does not match gap_bound {sg['gap_bound']}")
        print(f"{sg['name']}: signature {sig} beta {beta:.6g} gamma_w {sg['gamma_w']:.6g} gap {sg['gap']} kind {sg['kind']}"
              f" decoupling {worst_dec:.2g} coinner {worst_coinner:.2g} optimality {worst_opt:.2g}")

    perf = run([fdi, "performance", design, model, "--json"])
    for pg in perf["generators"]:
        g = gens[pg["name"]]
        for k in ("beta", "gamma_w", "gap"):
            a, b = pg[k], g["norms"][k]
            if (a is None) != (b is None) or (a is not None and abs(a - b) > REL * max(abs(b), 1e-300)):
                fail(f"{pg['name']}: fdi performance {k} {a} differs from the design's {b}")

    thr = f"{out}/{name}_thr.json"
    log = f"{out}/{name}_log.csv"
    run([fdi, "thresholds", design, model, "--scenario", scenario, "--runs", "20", "-o", thr], as_json=False)
    run([fdi, "simulate", model, "--scenario", scenario, "-o", log], as_json=False)
    rep = run([fdi, "replay", thr, log, "--json"])
    with open(scenario, "rb") as f:
        start = min(ft["start"] for ft in tomllib.load(f).get("faults", [{"start": 0.0}]))
    det_t = [e["time"] for e in rep["events"] if e["kind"] == "detected"]
    if not det_t or det_t[0] < start:
        fail(f"replay: no detection after the fault start {start}: {rep['events']}")
    c_file = f"{out}/{name}.c"
    run([fdi, "export-c", thr, "-o", c_file], as_json=False)
    if "design_desc" not in open(c_file).read():
        fail("export-c: no design descriptor in the C file")
    print(f"chain: thresholds, replay (detected at {det_t[0]} s, fault from {start} s), export-c: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
