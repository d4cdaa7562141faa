#!/usr/bin/python3
"""Reference solutions of algebraic Riccati equations from SciPy (independent of this project).

Writes riccati_reference.json beside this script: seeded random DARE and CARE problems (with and
without the cross term S and the descriptor matrix E) with SciPy's solve_discrete_are /
solve_continuous_are solution X. Run with Debian's /usr/bin/python3 (numpy + scipy):

    cd tests/reference/riccati && /usr/bin/python3 make_riccati_reference.py

Deterministic: every problem draws from numpy.random.RandomState(seed) with its own seed; every
number is written with repr() (shortest round-trip text), so two runs give identical files.
The script checks each SciPy solution itself (equation residual relative to the terms, closed
loop stable) and exits 1 if one fails.
"""
import json
import os
import sys

import numpy as np
import scipy
import scipy.linalg as sl


# Well-conditioned problems only: a draw whose ||X||_F exceeds this (a nearly unstabilizable pair,
# e.g. the CARE n = 4, m = 1 with S and E at seed 1053: ||X|| = 4.7e5, SciPy's own residual
# 6.5e-11) is replaced by the next seed.
MAX_NORM_X = 1e3


def problem(seed, kind, n, m, cross, descriptor):
    rng = np.random.RandomState(seed)
    A = rng.randn(n, n) / np.sqrt(n)
    if kind == "dare":
        A *= 1.3  # some eigenvalues outside the unit circle
    else:
        A += 0.3 * np.eye(n)  # some in the right half plane
    B = rng.randn(n, m)
    # [Q S; S' R] = L L' + 0.1 I: positive definite joint weight.
    L = rng.randn(n + m, n + m)
    W = L @ L.T / (n + m) + 0.1 * np.eye(n + m)
    Q, S, R = W[:n, :n], W[:n, n:], W[n:, n:]
    if not cross:
        S = np.zeros((n, m))
    E = np.eye(n) + 0.3 * rng.randn(n, n) / np.sqrt(n) if descriptor else None
    return A, B, Q, R, S, E


def certify(kind, A, B, Q, R, S, E, X):
    En = np.eye(A.shape[0]) if E is None else E
    if kind == "dare":
        G = A.T @ X @ B + S
        M = R + B.T @ X @ B
        K = np.linalg.solve(M, G.T)
        t1, t2 = A.T @ X @ A, -(En.T @ X @ En)
        lam = sl.eigvals(A - B @ K, En)
        stable = np.all(np.abs(lam) < 1)
    else:
        G = En.T @ X @ B + S
        K = np.linalg.solve(R, G.T)
        t1 = A.T @ X @ En
        t2 = t1.T
        lam = sl.eigvals(A - B @ K, En)
        stable = np.all(lam.real < 0)
    t3 = G @ K
    res = t1 + t2 - t3 + Q
    size = sum(np.linalg.norm(t) for t in (t1, t2, t3, Q))
    return np.linalg.norm(res) / size, bool(stable)


def rows(M):
    return [[float(v) for v in r] for r in np.atleast_2d(M)]


def main():
    cases = []
    seed = 1000
    sizes = [(1, 1), (2, 1), (3, 2), (4, 1), (5, 3), (8, 2), (12, 4)]
    worst = 0.0
    for kind in ("dare", "care"):
        for cross in (False, True):
            for descriptor in (False, True):
                for n, m in sizes:
                    solver = sl.solve_discrete_are if kind == "dare" else sl.solve_continuous_are
                    while True:  # the next seed until the problem is well conditioned
                        seed += 1
                        A, B, Q, R, S, E = problem(seed, kind, n, m, cross, descriptor)
                        # balanced=False with E: SciPy 1.10's balancing of the descriptor pencil
                        # returned a wrong X (seed 1009: residual 2e-2, 5e-16 unbalanced).
                        X = solver(A, B, Q, R, e=E, s=S if cross else None, balanced=E is None)
                        if np.linalg.norm(X) <= MAX_NORM_X:
                            break
                    res, stable = certify(kind, A, B, Q, R, S, E, X)
                    worst = max(worst, res)
                    if not (res < 1e-10 and stable):
                        print(f"seed {seed}: SciPy solution not certified (residual {res}, stable {stable})")
                        return 1
                    case = {"kind": kind, "seed": seed, "n": n, "m": m, "A": rows(A), "B": rows(B),
                            "Q": rows(Q), "R": rows(R), "X": rows(X), "scipy_residual": res}
                    if cross:
                        case["S"] = rows(S)
                    if descriptor:
                        case["E"] = rows(E)
                    cases.append(case)
    out = {
        "generator": "tests/reference/riccati/make_riccati_reference.py",
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "conventions": {
            "dare": "A'XA - E'XE - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q = 0 (scipy.linalg.solve_discrete_are)",
            "care": "A'XE + E'XA - (E'XB + S) R^-1 (B'XE + S') + Q = 0 (scipy.linalg.solve_continuous_are)",
            "selection": "a draw with ||X||_F > 1e3 (ill conditioned) is replaced by the next seed",
            "absent": "no S key: S = 0; no E key: E = I",
            "scipy_residual": "||equation||_F / sum of the Frobenius norms of its terms, at SciPy's X",
            "balanced": "SciPy's default balancing without E; balanced=False with E (its balanced descriptor solution was wrong for seed 1009)",
        },
        "cases": cases,
    }
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "riccati_reference.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"{len(cases)} cases, worst SciPy residual {worst:.3g}, written to {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
