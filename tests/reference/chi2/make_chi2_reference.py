#!/usr/bin/python3
"""Reference values of the chi-square upper tail and its inverse from SciPy (independent of this
project), for fdi/evaluation/chi_square.h. Writes chi2_reference.txt beside this script: one
line per value, "sf k x chi2.sf(x, k)" on a grid and "isf k P chi2.isf(P, k)" for the false-alarm
probabilities a threshold uses (plain text: the evaluation tests read it without a JSON library).
Run with Debian's /usr/bin/python3: cd tests/reference/chi2 && /usr/bin/python3 make_chi2_reference.py
Deterministic (no random numbers); numbers are written with repr() (shortest round trip).
"""
import os

import scipy
from scipy.stats import chi2

dofs = [0.5, 1, 2, 3, 4, 5, 8, 10, 20, 40, 50, 100, 200, 400, 1000]
probabilities = [0.5, 0.1, 0.05, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12]
sf = []
for k in dofs:
    for x in [1e-3, 0.1, 0.5, 1, 2, 5, 0.5 * k, k, 1.5 * k, 2 * k, 3 * k + 10, 5 * k + 50]:
        sf.append({"k": k, "x": float(x), "sf": float(chi2.sf(x, k))})
isf = [{"k": k, "P": P, "x": float(chi2.isf(P, k))} for k in dofs for P in probabilities]
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "chi2_reference.txt")
with open(path, "w") as f:
    f.write(f"# scipy.stats.chi2 (SciPy {scipy.__version__}); generator tests/reference/chi2/make_chi2_reference.py\n")
    f.write("# sf k x P(X > x) | isf k P x\n")
    for r in sf:
        f.write(f"sf {r['k']!r} {r['x']!r} {r['sf']!r}\n")
    for r in isf:
        f.write(f"isf {r['k']!r} {r['P']!r} {r['x']!r}\n")
print(f"{len(sf)} sf and {len(isf)} isf values written to {path}")
