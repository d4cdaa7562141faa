#!/usr/bin/env python3
"""fdi design --spec --minimal-bank on the Yuan et al. bank against FaultDetectionTools.jl's published
values (tests/cli/data/yuan/reference.json) and against SciPy.

Runs `fdi design MODEL --spec SPEC --sdeg -5 --minimal-bank --json -o OUT_MIN` and checks:
  - 18 generators whose orders are the published ones (as a multiset: the published list is in
    fdigenspec's row order, which the test file does not print), summing to 32 = generator_orders_sum;
  - minimal_bank_order = the published global minimal order 6, the certificate solved;
  - independently of the toolbox's reduction (SciPy): the Hankel singular values of the 18 generators
    that `fdi design MODEL --spec SPEC --sdeg -5 -o OUT` writes, stacked as one system (inputs by name, block-diagonal states): exactly
    minimal_bank_order of them above 1e-6 times the largest (the rest is the rounding of the
    Lyapunov solutions at a 32-fold eigenvalue -5), with a gap of at least 1e3 at that count.
Usage: check_minimal_bank.py FDI MODEL SPEC REFERENCE OUT OUT_MIN.  Exit 0 on agreement, 1 naming the
first difference, 77 when SciPy is missing."""
import json
import subprocess
import sys

try:
    import numpy as np
    import scipy.linalg as sl
except ImportError:
    print("SciPy not available")
    sys.exit(77)


def stacked(design):
    gens = design["residual_generators"]
    names = []
    for g in gens:
        for n in g["inputs"]:
            if n not in names:
                names.append(n)
    blocks_a, rows_b, blocks_c = [], [], []
    for g in gens:
        n = g["order"]
        a = np.array(g["A"], float).reshape(n, n)
        b = np.array(g["B"], float).reshape(n, -1)
        c = np.array(g["C"], float).reshape(-1, n)
        bb = np.zeros((n, len(names)))
        for k, name in enumerate(g["inputs"]):
            bb[:, names.index(name)] = b[:, k]
        blocks_a.append(a)
        rows_b.append(bb)
        blocks_c.append(c)
    return sl.block_diag(*blocks_a), np.vstack(rows_b), sl.block_diag(*blocks_c)


def main() -> int:
    fdi, model, spec, ref_path, out, out_min = sys.argv[1:7]
    with open(ref_path, encoding="utf-8") as f:
        ref = json.load(f)
    run = subprocess.run([fdi, "design", model, "--spec", spec, "--sdeg", "-5", "--minimal-bank", "--json", "-o", out_min],
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(f"fdi design exited {run.returncode}: {run.stderr.strip()}")
        return 1
    got = json.loads(run.stdout)
    orders = [g["order"] for g in got["generators"]]
    if len(orders) != ref["signatures"] or sorted(orders) != sorted(ref["orders"]):
        print(f"generator orders {orders}, published {ref['orders']}")
        return 1
    if got["generator_orders_sum"] != ref["orders_sum"] or sum(orders) != ref["orders_sum"]:
        print(f"generator_orders_sum {got['generator_orders_sum']}, published {ref['orders_sum']}")
        return 1
    if got["minimal_bank_order"] != ref["global_minimal_order"] or got["minimal_bank"]["status"] != "solved":
        print(f"minimal_bank_order {got['minimal_bank_order']} ({got['minimal_bank']['status']}), "
              f"published {ref['global_minimal_order']}")
        return 1
    run = subprocess.run([fdi, "design", model, "--spec", spec, "--sdeg", "-5", "-o", out], capture_output=True,
                         text=True, check=False)
    if run.returncode != 0:
        print(f"fdi design exited {run.returncode}: {run.stderr.strip()}")
        return 1
    with open(out, encoding="utf-8") as f:
        design = json.load(f)
    if "residual_generators" not in design or any("A" not in g for g in design["residual_generators"]):
        print(f"{out}: not the 18 separate generators")
        return 1
    a, b, c = stacked(design)
    p = sl.solve_continuous_lyapunov(a, -b @ b.T)
    q = sl.solve_continuous_lyapunov(a.T, -c.T @ c)
    hsv = np.sort(np.sqrt(np.abs(np.linalg.eigvals(p @ q))))[::-1]
    k = int(np.sum(hsv > 1e-6 * hsv[0]))
    gap = hsv[k - 1] / hsv[k] if k < len(hsv) else float("inf")
    if k != got["minimal_bank_order"] or gap < 1e3:
        print(f"SciPy: {k} Hankel singular values above 1e-6 of the largest (gap {gap:.3g}); fdi: {got['minimal_bank_order']}")
        return 1
    print(f"orders {sorted(orders)} (sum {sum(orders)}), minimal bank order {k} as published; SciPy Hankel singular "
          f"values {hsv[:k + 1]} (gap {gap:.3g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
