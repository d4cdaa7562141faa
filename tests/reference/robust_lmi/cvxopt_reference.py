#!/usr/bin/python3
"""Independent re-solution of the robust LMI problems here by CVXOPT (Andersen, Dahl &
Vandenberghe; cvxopt.solvers.sdp, a primal-dual interior-point method with Nesterov-Todd scaling),
a second solver beside CSDP (make_reference.sh).

Each *.dat-s file of this directory (written by the project's SDPA writer, solvers/sdpa_format.h:
`fdi design --method robust-lmi --sdpa`) is read as an SDPA sparse problem

    minimise c'x   subject to   sum_i x_i F_i - F_0 >= 0   (block diagonal; a negative block size
                                                             is a diagonal block: linear inequalities)

and handed to cvxopt.solvers.sdp as  G x + s = h, s >= 0  (the diagonal blocks) and
Gs_k x + S_k = hs_k, S_k >= 0 with Gs_k = -[vec F_1 ... vec F_m], hs_k = -F_0. The strict LMIs of
the design are non-strict here, so the value is the infimum the project's strictly feasible
point lies above. Tolerances: abstol = reltol = feastol = 1e-9 (CVXOPT's defaults are 1e-7, 1e-6,
1e-7), at most 400 iterations: the tightest that every file here meets (at 1e-10 several stop on a
singular scaling or at the iteration limit, with the same objective to 1e-11 where they finish).

Output: cvxopt.txt, one line per file "stem objective # status, gap, primal/dual infeasibility"
(17 digits), the CVXOPT version in its header. robust_lmi_test.cpp compares the project's
gamma (or gamma_ud + gamma_f) with it; CVXOPT is not needed to run the tests.
usage: /usr/bin/python3 tests/reference/robust_lmi/cvxopt_reference.py
"""
import glob
import os
import sys

import cvxopt
from cvxopt import matrix, solvers, spmatrix


def read_sdpa(path):
    """(c, blocks, entries): entries[(mat, blk)] = list of (i, j, v), 1-based as in the file."""
    tokens = []
    with open(path) as f:
        for line in f:
            if line.startswith(('"', '*')):
                continue
            tokens.append(line.replace(',', ' ').replace('{', ' ').replace('}', ' ').replace('(', ' ')
                          .replace(')', ' ').split())
    rows = [t for t in tokens if t]
    m = int(rows[0][0])
    nblocks = int(rows[1][0])
    blocks = [int(v) for v in rows[2]][:nblocks]
    c = [float(v) for v in rows[3]]
    if len(c) != m:
        raise ValueError('%s: c has %d entries, mDIM is %d' % (path, len(c), m))
    entries = {}
    for t in rows[4:]:
        mat, blk, i, j = (int(v) for v in t[:4])
        entries.setdefault((mat, blk), []).append((i, j, float(t[4])))
    return m, c, blocks, entries


def to_cvxopt(m, blocks, entries):
    """G, h (diagonal blocks) and Gs, hs (one per matrix block) of cvxopt.solvers.sdp."""
    Gi, Gj, Gv, h = [], [], [], []
    Gs, hs = [], []
    row0 = 0
    for b, size in enumerate(blocks, start=1):
        n = abs(size)
        if size < 0:
            hb = [0.0] * n
            for (i, j, v) in entries.get((0, b), []):
                hb[i - 1] -= v
            h.extend(hb)
            for x in range(1, m + 1):
                for (i, j, v) in entries.get((x, b), []):
                    Gi.append(row0 + i - 1)
                    Gj.append(x - 1)
                    Gv.append(-v)
            row0 += n
            continue
        H = matrix(0.0, (n, n))
        for (i, j, v) in entries.get((0, b), []):
            H[i - 1, j - 1] = -v
            H[j - 1, i - 1] = -v
        si, sj, sv = [], [], []
        for x in range(1, m + 1):
            for (i, j, v) in entries.get((x, b), []):
                si.append((i - 1) + (j - 1) * n)
                sj.append(x - 1)
                sv.append(-v)
                if i != j:
                    si.append((j - 1) + (i - 1) * n)
                    sj.append(x - 1)
                    sv.append(-v)
        Gs.append(spmatrix(sv, si, sj, (n * n, m)))
        hs.append(H)
    G = spmatrix(Gv, Gi, Gj, (row0, m)) if row0 else None
    return G, (matrix(h) if row0 else None), Gs, hs


def solve(path):
    m, c, blocks, entries = read_sdpa(path)
    G, h, Gs, hs = to_cvxopt(m, blocks, entries)
    solvers.options.update({'abstol': 1e-9, 'reltol': 1e-9, 'feastol': 1e-9, 'maxiters': 400,
                            'show_progress': False})
    kw = {'Gs': Gs, 'hs': hs}
    if G is not None:
        kw.update({'Gl': G, 'hl': h})
    sol = solvers.sdp(matrix(c), **kw)
    return sol


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    lines = ['# CVXOPT %s (cvxopt.solvers.sdp, abstol = reltol = feastol = 1e-9) on the SDPA files here; '
             'regenerate: /usr/bin/python3 cvxopt_reference.py' % cvxopt.__version__,
             '# stem objective c\'x # status, duality gap, primal and dual infeasibility']
    for path in sorted(glob.glob(os.path.join(here, '*.dat-s'))):
        stem = os.path.basename(path)[:-len('.dat-s')]
        sol = solve(path)
        lines.append('%s %.17g # %s, gap %.2e, pinf %.2e, dinf %.2e' % (
            stem, sol['primal objective'], sol['status'], sol['gap'], sol['primal infeasibility'],
            sol['dual infeasibility']))
        print(lines[-1], file=sys.stderr)
    with open(os.path.join(here, 'cvxopt.txt'), 'w') as f:
        f.write('\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
