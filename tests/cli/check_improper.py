#!/usr/bin/env python3
"""Independent checks of the exact fault detection design of an improper plant whose faults are
sensor faults (issue 17 item 2).  Usage: check_improper.py FDI MODEL OUTDIR [REFERENCE.json NAME]

For each fault f_j: `fdi design MODEL --faults f_j --json -o OUTDIR/...` must write a stable
generator Q with Q(s) [Gu(s) Gd(s); I 0] = 0 at sampled points (relative 1e-9; the plant evaluated
by NumPy from the model file: the [transfer] entries by Python, `^` read as `**`, or
C (sE - A)^-1 B + D from [matrices]), of order = its reported least order.  For a polynomial
[transfer] model (entries without division) the least orders are also derived here, without the
toolbox: a proper generator of order k that sees the sensor fault on y_j is p(s)/d(s) with p a
polynomial left null vector of [Gu Gd; I 0] of degree <= k and p_j != 0, so the least order is the
smallest k for which the left null space of the block Toeplitz matrix T_k of the coefficients has
a vector with a nonzero y_j block.  With REFERENCE.json NAME: `fdi signatures --json` must report,
for the signature that decouples no fault, the published left minimal indices ("degrees") and
nullspace dimension p - nrank.  Exit 0 when all hold, 1 naming the first failure."""
import json
import os
import re
import subprocess
import sys
import tomllib

try:
    import numpy as np
except ImportError:  # skipped (ctest SKIP_RETURN_CODE 77) where NumPy is missing
    sys.exit(77)

POINTS = [0.3 + 0.7j, -1.1 + 2.0j, 2.5j, 4.0 - 1.0j, -0.5 + 0.1j, 7.0 + 3.0j]


def fail(msg: str) -> int:
    print(msg)
    return 1


def plant_ud(model: dict):
    """G(s) = [Gu Gd; I 0] as a function of s, and its polynomial coefficients when it is one."""
    outs, ins = model["outputs"], model["inputs"]
    nu, nd = len(ins.get("u", [])), len(ins.get("d", []))
    p = len(outs)
    if "transfer" in model:
        tr = model["transfer"]
        cols = [(g, k) for g in ("u", "d") for k in range(len(ins.get(g, [])))]
        texts = [[tr[g][i][k] if g in tr else "0" for (g, k) in cols] for i in range(p)]

        def G(s):
            top = np.array([[complex(eval(t.replace("^", "**"), {"s": s})) for t in row] for row in texts])
            return np.vstack([top, np.hstack([np.eye(nu), np.zeros((nu, nd))])])

        poly = all("/" not in t for row in texts for t in row)
        return G, poly, p, nu, nd
    m = model["matrices"]
    A = np.array(m["A"], dtype=float)
    n = A.shape[0]
    E = np.array(m.get("E", np.eye(n)), dtype=float)
    B = np.hstack([np.array(m[k], dtype=float).reshape(n, -1) for k in ("Bu", "Bd") if k in m])
    C = np.array(m["C"], dtype=float)
    D = np.hstack([np.array(m[k], dtype=float).reshape(p, -1) for k in ("Du", "Dd") if k in m]) if (
        "Du" in m or "Dd" in m) else np.zeros((p, nu + nd))

    def G(s):
        top = C @ np.linalg.solve(s * E - A, B) + D
        return np.vstack([top, np.hstack([np.eye(nu), np.zeros((nu, nd))])])

    return G, False, p, nu, nd


def coefficients(G, rows: int, cols: int, degree: int = 8):
    """Coefficients G_0..G_degree of a polynomial matrix by interpolation on the unit circle."""
    N = 2 * (degree + 1)
    z = np.exp(2j * np.pi * np.arange(N) / N)
    vals = np.array([G(zk) for zk in z])  # N x rows x cols
    c = np.fft.fft(vals, axis=0).real / N  # G(z_k) = sum_l c_l z_k^l  ->  c_l = (1/N) sum_k G(z_k) z_k^-l
    return [c[l] for l in range(degree + 1)]


def least_orders_by_toeplitz(G, rows: int, cols: int, kmax: int = 8):
    Gk = coefficients(G, rows, cols)
    while len(Gk) > 1 and np.abs(Gk[-1]).max() < 1e-9:
        Gk.pop()
    d = len(Gk) - 1
    least = [None] * rows
    for k in range(kmax + 1):
        T = np.zeros((rows * (k + 1), cols * (k + d + 1)))
        for i in range(k + 1):
            for j, c in enumerate(Gk):
                T[rows * i:rows * (i + 1), cols * (i + j):cols * (i + j + 1)] = c
        U, s, _ = np.linalg.svd(T)
        rank = int(np.sum(s > 1e-10 * s[0])) if s.size else 0
        N = U[:, rank:]  # columns: left null vectors of T_k
        for y in range(rows):
            if least[y] is None and N.shape[1] > 0:
                block = N[[i * rows + y for i in range(k + 1)], :]
                if np.linalg.norm(block) > 1e-8:
                    least[y] = k
    return least


def main() -> int:
    fdi, model_path, outdir = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(model_path, "rb") as f:
        model = tomllib.load(f)
    G, poly, p, nu, nd = plant_ud(model)
    sensor = {f["name"]: model["outputs"].index(f["sensor"]) for f in model.get("faults", []) if "sensor" in f}
    faults = model["inputs"].get("f", [])
    if sorted(sensor) != sorted(faults):
        return fail(f"{model_path}: every fault must be a sensor fault ([[faults]] sensor = ...)")
    least = least_orders_by_toeplitz(G, p + nu, nu + nd) if poly else None
    base = os.path.splitext(os.path.basename(model_path))[0]
    for f in faults:
        out = os.path.join(outdir, f"improper_{base}_{f}.json")
        r = subprocess.run([fdi, "design", model_path, "--faults", f, "--json", "-o", out],
                           capture_output=True, text=True, check=False)
        if r.returncode != 0:
            return fail(f"{model_path}: fdi design --faults {f} exited {r.returncode}: {r.stderr.strip()}")
        g = json.loads(r.stdout)["generators"][0]
        with open(out, encoding="utf-8") as fh:
            q = json.load(fh)["residual_generators"][0]
        A = np.array(q["A"], dtype=float).reshape(q["order"], -1)
        B = np.array(q["B"], dtype=float).reshape(q["order"], -1)
        C = np.array(q["C"], dtype=float).reshape(-1, q["order"]) if q["order"] else np.zeros((1, 0))
        D = np.array(q["D"], dtype=float).reshape(1, -1)
        if A.size and not np.all(np.linalg.eigvals(A).real < 0):
            return fail(f"{model_path}: {f}: the generator is not stable")
        worst = 0.0
        for s in POINTS:
            Q = D + (C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) if A.size else 0)
            Gs = G(s)
            worst = max(worst, np.linalg.norm(Q @ Gs) / (np.linalg.norm(Q) * np.linalg.norm(Gs)))
            if abs(Q[0, sensor[f]]) < 1e-6 * np.linalg.norm(Q):
                return fail(f"{model_path}: {f}: the generator does not see y{sensor[f] + 1} at s = {s}")
        if worst > 1e-9:
            return fail(f"{model_path}: {f}: Q [Gu Gd; I 0] = {worst:.3g} relative, above 1e-9")
        if q["order"] != g["least_order"]:
            return fail(f"{model_path}: {f}: order {q['order']} != least order {g['least_order']}")
        if least is not None and g["least_order"] != least[sensor[f]]:
            return fail(f"{model_path}: {f}: least order {g['least_order']}, the block Toeplitz test gives "
                        f"{least[sensor[f]]}")
        print(f"{model_path}: {f}: order {q['order']} = least order"
              f"{'' if least is None else ' = block Toeplitz ' + str(least[sensor[f]])}, decoupling {worst:.2g}")
    if len(sys.argv) > 5:
        with open(sys.argv[4], encoding="utf-8") as fh:
            ref = json.load(fh)[sys.argv[5]]
        r = subprocess.run([fdi, "signatures", model_path, "--json"], capture_output=True, text=True, check=False)
        if r.returncode != 0:
            return fail(f"{model_path}: fdi signatures exited {r.returncode}: {r.stderr.strip()}")
        j = json.loads(r.stdout)
        full = [1] * len(faults)
        if full not in j["signatures"]:
            return fail(f"{model_path}: the all-faults signature is not achievable: {j['signatures']}")
        i = j["signatures"].index(full)
        if j["degrees"][i] != ref["degrees"] or j["rdims"][i] != p - ref["nrank"] or j["orders"][i] != sum(ref["degrees"]):
            return fail(f"{model_path}: degrees {j['degrees'][i]}, rdim {j['rdims'][i]}, order {j['orders'][i]}; "
                        f"the reference has degrees {ref['degrees']}, rdim {p - ref['nrank']}")
        print(f"{model_path}: signatures: degrees {j['degrees'][i]}, rdim {j['rdims'][i]} as the reference")
    return 0


if __name__ == "__main__":
    sys.exit(main())
