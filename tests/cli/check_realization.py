#!/usr/bin/env python3
"""Independent check of the realization `fdi analyze MODEL --json` prints for a transfer-function
model: the entries as written (evaluated by Python, `^` read as `**`, at the nominal parameters)
against C (l E - A)^-1 B + D solved by NumPy at sampled complex points; prints the worst relative
difference, exit 1 above the bound.  Usage: check_realization.py FDI MODEL [BOUND=1e-12]"""
import json
import subprocess
import sys

try:
    import numpy as np
except ImportError:  # skipped (ctest SKIP_RETURN_CODE 77) where NumPy is missing
    sys.exit(77)

POINTS = [0.3 + 0.7j, -1.1 + 2.0j, 2.5j, 4.0 - 1.0j, -0.5 + 0.1j, 7.0 + 3.0j]


def main() -> int:
    fdi, model = sys.argv[1], sys.argv[2]
    bound = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-12
    out = subprocess.run([fdi, "analyze", model, "--json"], capture_output=True, text=True, check=True)
    j = json.loads(out.stdout)
    t, r = j["transfer"], j["realization"]
    var = t["variable"]
    cols = [g for g in ("u", "d", "w", "f") if g in t]
    entries = [[e for row in rows for e in row] for rows in zip(*(t[g] for g in cols))]
    names = {p["name"]: p["value"] for p in j["parameters"]}  # the nominal point
    A, E, B, C, D = (np.array(r[k], dtype=float).reshape(-1, len(r[k][0]) if r[k] and r[k][0] else 0)
                     for k in ("A", "E", "B", "C", "D"))
    worst = 0.0
    for lam in POINTS:
        G = np.array([[complex(eval(e.replace("^", "**"), {**names, var: lam})) for e in row] for row in entries])
        R = D.astype(complex)
        if A.size:
            R = R + C @ np.linalg.solve(lam * E - A, B)
        worst = max(worst, np.linalg.norm(R - G) / max(np.linalg.norm(G), 1e-300))
    print(f"{model}: order {r['order']} (exact {r['exact_order']}), worst relative difference {worst:.3g}")
    return 0 if worst <= bound else 1


if __name__ == "__main__":
    sys.exit(main())
