#!/usr/bin/env python3
"""fdi select --include robust-lmi (issue 22 item 5; CONTRACTS.md section 15).

usage: check_select_robust_lmi.py FDI MODEL OUTDIR NAME [--selected] [SELECT OPTIONS...]

Runs `fdi select MODEL [OPTIONS] --json` without and with `--include robust-lmi` and checks:
  - without the option nothing changed: the run with it lists the same nullspace candidates first,
    every key equal except the rank and the two keys the option adds ("kind": "nullspace",
    "gamma_guaranteed": null), in the same relative order of the ranking;
  - every robust candidate ("kind": "robust-lmi") has its LMI figures, gamma <= gamma_guaranteed
    (the bound holds at every point of the box, gamma is a point's value), and one filter attempt of
    selection.robust_lmi.filters (all faults, then one per fault) names it;
  - one ranking by the same key: the ranked candidates of both kinds in ascending gamma; when every
    filter failed (the wheel drive), the selection and isolation matrix of the run without the option;
  - with --selected: a robust candidate is selected, and its generator in the design file is an
    ordinary one (`fdi performance` reads the file); its gamma recomputed by NumPy from the file's
    Q and the model file's matrices evaluated here (check_select_approximate.plant) at the
    candidate's maximiser (a copy of the model file with the nominal values replaced):
    max over 4000 frequencies of ||Q(jw) [Gu Gd; I 0](jw)||_2 within 1e-3 below gamma, never above
    it by more than 1e-6 (a grid bounds the supremum from below); `fdi performance` of the file on that
    copy reports exact_u within 1e-3 above NumPy's value, never below it by more than 1e-6.
Exit 1 with the reason on the first failure; 77 (skipped) without NumPy.
"""
import json
import math
import re
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(77)
sys.path.insert(0, __import__("os").path.dirname(__file__))
from check_select_approximate import plant, response  # noqa: E402


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(" ".join(cmd) + f": exit {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout), p.stderr


def main():
    fdi, model, out, name = sys.argv[1:5]
    rest = sys.argv[5:]
    want_selected = "--selected" in rest
    opts = [a for a in rest if a != "--selected"]
    a, _ = run([fdi, "select", model, *opts, "-o", f"{out}/{name}_plain.json", "--json"])
    b, err = run([fdi, "select", model, *opts, "--include", "robust-lmi", "-o", f"{out}/{name}_robust.json", "--json"])

    n = len(a["candidates"])
    cb = b["candidates"]
    for k in range(n):
        x, y = dict(a["candidates"][k]), dict(cb[k])
        if y.pop("kind", None) != "nullspace" or "gamma_guaranteed" not in y or y.pop("gamma_guaranteed") is not None:
            fail(f"candidate {k}: a nullspace row needs kind nullspace and gamma_guaranteed null")
        x.pop("rank"), y.pop("rank")
        if x != y:
            fail(f"candidate {k} differs with --include robust-lmi")
    if [i for i in b["ranking"] if i < n] != a["ranking"]:
        fail("the nullspace candidates' relative ranking changed")
    if "include" in a["options"] or b["options"].get("include") != ["robust-lmi"]:
        fail("options.include")
    plain = json.load(open(a["design"]))
    for text in (json.dumps(a), json.dumps(plain["selection"]), json.dumps(plain["provenance"])):
        if any(k in text for k in ('"robust_lmi"', '"gamma_guaranteed"', '"kind"', '"include"', "robust LMI")):
            fail("a run without --include has a key or note of the robust filters")
    if any("robust_lmi" in g for g in plain["residual_generators"]):
        fail("a run without --include wrote robust_lmi figures")

    robust = cb[n:]
    filters = b["robust_lmi"]["filters"]
    nf = len(b["faults"])
    if len(filters) != (1 if nf == 1 else nf + 1):
        fail(f"{len(filters)} filters for {nf} faults")
    if filters[0]["faults"] != b["faults"] or any(f["faults"] != [b["faults"][j]] for j, f in enumerate(filters[1:])):
        fail("the filters are not all faults, then one per fault")
    named = [f["candidate"] for f in filters if f["candidate"] is not None]
    if named != [c["index"] for c in robust]:
        fail(f"filters name candidates {named}, the robust rows are {[c['index'] for c in robust]}")
    for f in filters:
        if f["candidate"] is None and (f["status"] in ("solved", "solved_inaccurate") or not f["message"]):
            fail("an attempt without a candidate needs a failed status and a message")
        if f["candidate"] is None and "is not a candidate" not in err:
            fail("a failed filter is not on stderr")
    for c in robust:
        if c["kind"] != "robust-lmi" or c["robust_lmi"]["gamma_guaranteed"] != c["gamma_guaranteed"]:
            fail(f"candidate {c['index']}: robust keys")
        if c["gamma"] is None or c["gamma_guaranteed"] is None or not c["gamma"] <= c["gamma_guaranteed"]:
            fail(f"candidate {c['index']}: gamma {c['gamma']} above gamma_guaranteed {c['gamma_guaranteed']}")
    if not robust and (b["selected"] != a["selected"] or b["isolation_matrix"] != a["isolation_matrix"]):
        fail("no robust candidate, yet the selection differs from the run without the option")
    gam = [cb[i]["gamma"] if cb[i]["gamma"] is not None else math.inf for i in b["ranking"]]
    if gam != sorted(gam):
        fail("the ranking is not by ascending gamma over both kinds")
    print(f"{name}: {n} nullspace + {len(robust)} robust candidates ({len(filters) - len(robust)} filters failed), "
          f"ranks of the robust ones {[b['ranking'].index(c['index']) + 1 for c in robust if c['index'] in b['ranking']]}, "
          f"selected {b['selected']}")

    sel_robust = [i for i in b["selected"] if i >= n]
    if not want_selected:
        return
    if not sel_robust:
        fail("no robust candidate selected")
    k = sel_robust[0]
    c = cb[k]
    s = b["selected"].index(k)
    design = json.load(open(b["design"]))
    g = design["residual_generators"][s]
    if g.get("robust_lmi", {}).get("gamma_guaranteed") != c["gamma_guaranteed"] or g.get("candidate") != k:
        fail("the written generator does not carry its candidate's robust_lmi figures")
    text = open(model).read()
    for p, v in c["maximiser"].items():
        text, count = re.subn(r"^(\s*" + re.escape(p) + r"\s*=\s*\{\s*nominal\s*=\s*)[^,]+", r"\g<1>" + repr(v), text,
                              count=1, flags=re.M)
        if count != 1:
            fail(f"parameter {p} not found in {model}")
    at = f"{out}/{name}_at_maximiser.toml"
    open(at, "w").write(text)
    run([fdi, "performance", b["design"], model, "--json"])  # an ordinary generator of the document
    A, B, C, D, outs, ins = plant(fdi, at)
    Bud, Dud = np.hstack([B["u"], B["d"]]), np.hstack([D["u"], D["d"]])
    nu, nud = B["u"].shape[1], Bud.shape[1]
    nq, ni = g["order"], len(g["inputs"])
    Dq = np.array(g["D"], dtype=float).reshape(-1, ni)
    Aq = np.array(g["A"], dtype=float).reshape(nq, nq)
    Bq = np.array(g["B"], dtype=float).reshape(nq, ni)
    Cq = np.array(g["C"], dtype=float).reshape(Dq.shape[0], nq)
    if g["inputs"] != outs + ins["u"]:
        fail(f"generator inputs {g['inputs']}")
    lower = np.eye(nu, nud)  # the reads' u rows: [Gu Gd; I 0]
    worst = 0.0
    for w in np.concatenate([[0.0, c["peak_frequency"] or 0.0], np.logspace(-4, 4, 4000)]):
        s_ = 1j * w
        M = np.vstack([response(A, Bud, C, Dud, s_), lower])
        worst = max(worst, np.linalg.norm(response(Aq, Bq, Cq, Dq, s_) @ M, 2))
    gamma = c["gamma"]
    if not (gamma * (1 - 1e-3) <= worst <= gamma * (1 + 1e-6)):
        fail(f"NumPy at the maximiser: {worst}; the selection's gamma {gamma}")
    # fdi performance on the copy: its certified exact_u = ||Ru||_inf is the same map (a stiff
    # filter's minimal realization once cut the mode carrying Ru: exact_u read 3.6e-10).
    perf, _ = run([fdi, "performance", b["design"], at, "--json"])
    eu = next(x["exact_u"] for x in perf["generators"] if x["name"] == g["name"])
    if not (worst * (1 - 1e-6) <= eu <= worst * (1 + 1e-3)):
        fail(f"fdi performance at the maximiser: exact_u {eu}; NumPy {worst}")
    print(f"{name}: selected robust candidate {k} ({g['name']}), gamma {gamma:.6g}, NumPy at the maximiser {worst:.6g}, "
          f"gamma_guaranteed {c['gamma_guaranteed']:.6g}")


if __name__ == "__main__":
    main()
