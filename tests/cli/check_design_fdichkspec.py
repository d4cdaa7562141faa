#!/usr/bin/env python3
"""Checks the efdsyn / fdichkspec information of `fdi design --json` (CONTRACTS.md section 9).

  check_design_fdichkspec.py reference FDI REFERENCE.json NAME OUTDIR MODEL...
      designs the reference's signatures (--spec) on every form of the plant and checks rdims,
      orders, least_orders against the published values, degrees summing to orders, and every
      scalar generator of least order (its order in the design file = least_orders).
  check_design_fdichkspec.py rdim FDI MODEL OUTDIR
      designs --rdim k for k = 1 .. the nullspace dimension and certifies each generator by its
      defining properties: k outputs in the design file, normal rank k (the singular values of
      Q(s) (Q(z)) at sampled points, computed here with NumPy from the written matrices), decoupling
      certificate below 1e-8, order 'least_order' at k = 1 and the full basis order at k = dim
      (a nonsingular combination of a minimal basis keeps its McMillan degree); then k = dim + 1
      must exit 2 naming --rdim and the dimension, writing nothing.
  check_design_fdichkspec.py hdesign FDI MODEL OUTDIR [design options...]
      efdsyn's HDesign round trip: each generator's reported "hdesign" given back with --hdesign
      ("H", or "rows" for --spec / --all) designs the same generators (transfer matrices at sampled
      points equal to 1e-9 relative, same outputs and orders).
Exit 0 when all hold, 1 naming the first failure."""
import json
import os
import subprocess
import sys

try:
    import numpy as np
except ImportError:  # skipped (ctest SKIP_RETURN_CODE 77) where NumPy is missing
    sys.exit(77)

KEYS = ("rdims", "orders", "least_orders")


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=False)


def fail(msg):
    print(msg)
    return 1


def design(fdi, model, out, *extra):
    r = run([fdi, "design", model, "-o", out, "--json", *extra])
    if r.returncode != 0:
        raise RuntimeError(f"{model}: fdi design {' '.join(extra)} exited {r.returncode}: {r.stderr.strip()}")
    with open(out, encoding="utf-8") as f:
        return json.loads(r.stdout), json.load(f)


def reference(fdi, ref_path, name, outdir, models):
    with open(ref_path, encoding="utf-8") as f:
        ref = json.load(f)[name]
    spec = os.path.join(outdir, f"{name}_spec.json")
    with open(spec, "w", encoding="utf-8") as f:
        json.dump({"signatures": ref["signatures"]}, f)
    for model in models:
        out = os.path.join(outdir, f"{name}_{os.path.basename(model)}.json")
        got, doc = design(fdi, model, out, "--spec", spec)
        for key in KEYS:
            if got.get(key) != ref[key]:
                return fail(f"{model}: design {key} = {got.get(key)}, the reference ({name}) has {ref[key]}")
        for g, d, o, lo in zip(got["generators"], got["degrees"], got["orders"], got["least_orders"]):
            if sum(d) != o or g["degrees"] != d or g["basis_order"] != o or g["least_order"] != lo:
                return fail(f"{model}: {g['name']}: degrees {d} / basis_order / least_order disagree")
            if g["rdim"] != 1 or g["order"] != lo:
                return fail(f"{model}: {g['name']}: rdim {g['rdim']}, order {g['order']}: not a scalar of least order {lo}")
        orders = [x["order"] for x in doc["residual_generators"]]
        if orders != ref["least_orders"]:
            return fail(f"{model}: the design file's orders {orders} differ from least_orders {ref['least_orders']}")
        print(f"{model}: design --spec: {', '.join(f'{k} {got[k]}' for k in KEYS)}, degrees {got['degrees']}: as the reference")
    return 0


def normal_rank(g, points):
    """The smallest rank of Q(s) = C (sI - A)^-1 B + D over the points (relative 1e-9 test)."""
    n = g["order"]
    D = np.array(g["D"], dtype=float)
    A, B, C = (np.array(g[k], dtype=float) for k in "ABC") if n else (None, None, None)
    ranks = []
    for s in points:
        Q = D.astype(complex)
        if n:
            Q = Q + C @ np.linalg.solve(s * np.eye(n) - A, B)
        sv = np.linalg.svd(Q, compute_uv=False)
        ranks.append(int(np.sum(sv > 1e-9 * sv[0])) if sv.size and sv[0] > 0 else 0)
    return min(ranks)


def rdim(fdi, model, outdir):
    first, _ = design(fdi, model, os.path.join(outdir, "rdim_1.json"))
    dim, basis_order, least = first["rdims"][0], first["orders"][0], first["least_orders"][0]
    if dim < 2:
        return fail(f"{model}: nullspace dimension {dim}: no multi-output residual to test")
    previous = -1
    for k in range(1, dim + 1):
        got, doc = design(fdi, model, os.path.join(outdir, f"rdim_{k}.json"), "--rdim", str(k))
        g, gf = got["generators"][0], doc["residual_generators"][0]
        if g["rdim"] != k or gf["outputs"] != k or len(gf["D"]) != k:
            return fail(f"{model}: --rdim {k}: {g['rdim']} residuals reported, {len(gf['outputs'])} in the file")
        r = normal_rank(gf, [0.37j, 1.3 + 2.1j, 5.0j])
        if r != k:
            return fail(f"{model}: --rdim {k}: normal rank {r} of Q(s) (expected {k})")
        if not g["decoupling_residual"] <= 1e-8:
            return fail(f"{model}: --rdim {k}: decoupling residual {g['decoupling_residual']}")
        if k == 1 and g["order"] != least:
            return fail(f"{model}: --rdim 1: order {g['order']} is not the least order {least}")
        if k == dim and g["order"] != basis_order:
            return fail(f"{model}: --rdim {k}: order {g['order']}, the full basis has order {basis_order}")
        if g["order"] < previous:
            return fail(f"{model}: --rdim {k}: order {g['order']} below that of rdim {k - 1}")
        previous = g["order"]
        print(f"{model}: --rdim {k}: order {g['order']}, normal rank {r}, decoupling {g['decoupling_residual']:.2e}")
    out = os.path.join(outdir, "rdim_over.json")
    if os.path.exists(out):
        os.remove(out)
    r = run([fdi, "design", model, "-o", out, "--rdim", str(dim + 1)])
    want = f"--rdim: {dim + 1} exceeds the dimension {dim} of the left nullspace"
    if r.returncode != 2 or want not in r.stderr or model not in r.stderr or r.stderr.count("\n") != 1 or os.path.exists(out):
        return fail(f"{model}: --rdim {dim + 1}: exit {r.returncode}, stderr {r.stderr!r} (expected exit 2, one line: {want})")
    print(f"{model}: --rdim {dim + 1}: exit 2, {r.stderr.strip()}")
    return 0


def transfer(g, points):
    """Q(s) (Q(z)) of a written generator at the points."""
    n = g["order"]
    D = np.array(g["D"], dtype=float)
    out = []
    for s in points:
        Q = D.astype(complex)
        if n:
            A, B, C = (np.array(g[k], dtype=float) for k in "ABC")
            Q = Q + C @ np.linalg.solve(s * np.eye(n) - A, B)
        out.append(Q)
    return out


def hdesign(fdi, model, outdir, *extra):
    """efdsyn's round trip (FaultDetectionTools.jl test_efdsyn.jl: "the same results must result
    using the resulting design matrix H"): design, take each generator's reported H, design again
    with --hdesign, and compare the written generators' transfer matrices at sampled points."""
    tag = os.path.basename(model) + "_".join(extra).replace("/", "_").replace("-", "")
    first, doc1 = design(fdi, model, os.path.join(outdir, f"hd_{tag}_1.json"), *extra)
    hs = [g["hdesign"] for g in first["generators"]]
    bank = "--spec" in extra or "--all" in extra
    hpath = os.path.join(outdir, f"hd_{tag}_H.json")
    with open(hpath, "w", encoding="utf-8") as f:
        json.dump({"rows": hs} if bank else {"H": hs[0]}, f)
    again = [x for i, x in enumerate(extra) if x != "--rdim" and (i == 0 or extra[i - 1] != "--rdim")]
    second, doc2 = design(fdi, model, os.path.join(outdir, f"hd_{tag}_2.json"), *again, "--hdesign", hpath)
    points = [0.37j, 1.3 + 2.1j, 5.0j]
    worst = 0.0
    for g1, g2 in zip(doc1["residual_generators"], doc2["residual_generators"]):
        if g1["outputs"] != g2["outputs"] or g1["order"] != g2["order"]:
            return fail(f"{model} {extra}: {g1['name']}: outputs/order {g1['outputs']}/{g1['order']} then {g2['outputs']}/{g2['order']}")
        for q1, q2 in zip(transfer(g1, points), transfer(g2, points)):
            worst = max(worst, np.linalg.norm(q1 - q2) / max(np.linalg.norm(q1), 1e-300))
    if len(doc1["residual_generators"]) != len(doc2["residual_generators"]) or not worst <= 1e-9:
        return fail(f"{model} {extra}: --hdesign of the reported H differs: relative {worst:.2e}")
    rep = [g["hdesign"] for g in second["generators"]]
    if any(len(h) != len(h2) or len(h[0]) != len(h2[0]) for h, h2 in zip(hs, rep)):
        return fail(f"{model} {extra}: the H reported back has another size")
    print(f"{model} {' '.join(extra)}: {len(hs)} generator(s), --hdesign of the reported H: same Q to {worst:.1e}")
    return 0


def main():
    try:
        if sys.argv[1] == "reference":
            return reference(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6:])
        if sys.argv[1] == "rdim":
            return rdim(sys.argv[2], sys.argv[3], sys.argv[4])
        if sys.argv[1] == "hdesign":
            return hdesign(sys.argv[2], sys.argv[3], sys.argv[4], *sys.argv[5:])
    except RuntimeError as e:
        return fail(str(e))
    return fail("usage: check_design_fdichkspec.py reference|rdim ...")


if __name__ == "__main__":
    sys.exit(main())
