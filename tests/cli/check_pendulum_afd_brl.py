#!/usr/bin/env python3
"""The pendulum (w = xi): an approximate detector of f_theta against the BRL observer, both measured by
`fdi performance` (issue 15 acceptance; designs/pendulum/README.md).

usage: check_pendulum_afd_brl.py FDI MODEL OUTDIR

1. `fdi design MODEL --method approximate`: xi enters like u but is not measured; the nullspace of
   [Gu Gw; I 0] still sees f_theta, so the filter is noise-free (kind noise_free, gap infinite).
2. `fdi reconstruct MODEL --json` (Tan & Habib's BRL observer, gamma = ||xi -> e_f||_inf): its
   continuous observer x^' = A x^ + B u + L (y1 - C1 x^), f^ = W (Tr y - Tr C x^) (y1 = Tr[:3] y) written
   here, with the model's matrices evaluated by check_select_approximate.plant(), as a hand-made
   residual generator r = f^ on [y; u] of a design file.
3. `fdi performance` of both files: the observer reconstructs f_theta exactly (beta = 1 to 1e-9, Ru = 0),
   its gamma_w equals the observer's own ||xi -> e_f||_inf (reconstruct's "hinf") to 1e-6, so its gap is
   1/gamma; the approximate filter has gamma_w at rounding level relative to its size and an infinite gap,
   beta > 0, Ru = 0. Prints the figures of designs/pendulum/README.md. Exit 1 on a failure, 77 without NumPy.
"""
import json
import os
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_select_approximate import plant, run  # noqa: E402


def fail(msg):
    sys.exit("check_pendulum_afd_brl: " + msg)


def main():
    fdi, model, out = sys.argv[1:4]
    afd = f"{out}/pendulum_afd.json"
    dj = run([fdi, "design", model, "--method", "approximate", "-o", afd, "--json"])
    if dj["generators"][0]["kind"] != "noise_free":
        fail(f"the approximate filter is not noise-free: {dj['generators'][0]['kind']}")
    rj = run([fdi, "reconstruct", model, "-o", f"{out}/pendulum_brl_obs.json", "--json"])
    A, B, C, D, outs, ins = plant(fdi, model)
    L, Tr, W = (np.array(rj[k], dtype=float) for k in ("L", "Tr", "W"))
    p = len(outs)
    Tr1 = Tr[: L.shape[1], :]
    Ao = A - L @ Tr1 @ C
    Bo = np.hstack([L @ Tr1, B["u"] - L @ Tr1 @ D["u"]])
    Co = -W @ Tr @ C
    Do = np.hstack([W @ Tr, -W @ Tr @ D["u"]])
    doc = json.load(open(afd))
    hand = {k: doc[k] for k in ("format", "model", "signals", "faults")}
    hand["provenance"] = {"tool": "check_pendulum_afd_brl.py", "version": "0", "created": "2026-12-24T00:00:00Z",
                          "notes": ["the BRL observer of fdi reconstruct as a residual generator r = f^"]}
    hand["residual_generators"] = [{
        "name": "brl", "signature": [1], "order": int(Ao.shape[0]), "inputs": outs + ins["u"],
        "domain": "continuous", "ts": None, "A": Ao.tolist(), "B": Bo.tolist(), "C": Co.tolist(), "D": Do.tolist()}]
    hand["decision"] = {"method": "exact"}
    brl = f"{out}/pendulum_brl_generator.json"
    with open(brl, "w") as f:
        json.dump(hand, f)
    pa = run([fdi, "performance", afd, model, "--json"])["generators"][0]
    pb = run([fdi, "performance", brl, model, "--json"])["generators"][0]
    if not (abs(pb["beta"] - 1.0) <= 1e-9):
        fail(f"the observer does not reconstruct f_theta exactly: beta {pb['beta']}")
    if not (pb["exact_u"] <= 1e-9 * pb["q_norm"]):
        fail(f"the observer's residual sees u: {pb['exact_u']}")
    if abs(pb["gamma_w"] - rj["hinf"]) > 1e-6 * rj["hinf"]:
        fail(f"gamma_w {pb['gamma_w']} of the observer differs from its ||xi -> e_f|| {rj['hinf']}")
    if pa["gap"] is not None or not pa["gap_infinite"] or not (pa["gamma_w"] <= 1e-10 * pa["q_norm"]):
        fail(f"the approximate filter is not noise-free by fdi performance: gamma_w {pa['gamma_w']}, gap {pa['gap']}")
    if not (pa["beta"] > 0 and pa["exact_u"] <= 1e-9 * pa["q_norm"]):
        fail(f"the approximate filter: beta {pa['beta']}, exact_u {pa['exact_u']}")
    print(f"BRL observer (fdi reconstruct, gamma_lmi {rj['gamma']:.6g}): order {pb['order']}, beta {pb['beta']:.10g}, "
          f"gamma_w {pb['gamma_w']:.6g}, gap {pb['gap']:.6g} = 1/gamma_w")
    print(f"approximate filter (fdi design --method approximate): order {pa['order']}, beta {pa['beta']:.6g}, "
          f"gamma_w {pa['gamma_w']:.3g} (q_norm {pa['q_norm']:.3g}), gap infinite (noise-free)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
