#!/usr/bin/python3
"""Writes the BRL observer family of ../shared/reference/brl for bench/sdp: for every instance
<tag>.dat-s (the SDPA file of brl_family.build, the reference problem) and <tag>.txt (the data
A, C, Bw, Dw, from which sdp_brl_benchmark builds the same problem with fdi::solvers' builder).

usage: make_brl.py OUTDIR N1,N2,... [BRL_DIR]   (variants: plain and P >= I, as in brl_family)
"""
import os, sys

out = sys.argv[1]
ns = [int(v) for v in sys.argv[2].split(",")]
brl_dir = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(__file__), "../../../shared/reference/brl")
sys.path.insert(0, os.path.abspath(brl_dir))
import brl_family as bf  # noqa: E402

os.makedirs(out, exist_ok=True)
for n in ns:
    d = bf.generate(n, "u")
    for eps in (0.0, 1.0):
        tag = f"brl_u_n{n:03d}" + ("" if eps == 0 else f"_PgeI{eps:g}")
        prob = bf.build(d, eps)
        prob.write_sdpa(os.path.join(out, tag + ".dat-s"), comment=f"{tag}: brl_family.py, min eta = gamma^2")
        with open(os.path.join(out, tag + ".txt"), "w") as f:
            f.write(f"{n} {d['p']} {d['nq']} {d['nw']} {eps!r}\n")
            for key in ("A", "C", "Bw", "Dw"):
                M = d[key]
                f.write(" ".join(repr(float(v)) for v in M.flatten(order="C")) + "\n")
        print(tag)
