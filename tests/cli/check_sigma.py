#!/usr/bin/env python3
"""Independent check of `fdi plot --sigma` (CONTRACTS.md section 12): the curves of --json against
NumPy, and the SVG against the curves.

NumPy side (no code of the project): the model's matrices are built from the TOML file itself
(tomllib; parameters and matrix entries evaluated by Python, `^` read as `**`; [[faults]] sensor /
actuator columns), at the nominal point and at every vertex of the parameter box; the design's
generators Q = (A, B, C, D) are read from the design file. At every frequency of the JSON:
    plant:  G_g(jw) = C (jw I - A)^-1 B_g + D_g for each group g, singular values by np.linalg.svd;
    design: R(jw) = Q(jw) [G_cols(jw); I_u] (Q's inputs matched by name to outputs y and controls u; a
            discrete Q at z = exp(jw ts) with the model discretized by SciPy's ZOH, cont2discrete),
            Rf_j = |R column of fault j|, Rw, Rd singular values, leak = max over the vertices of
            sigma_max(Q(jw) [Gu(D) Gd(D); I 0](jw)).
Each value must agree within BOUND relative to the scale of the product, ||Q(jw)|| ||[G_cols; I](jw)||
(the size of its rounding; the plant: sigma_1 of the map); the worst relative difference to the value
itself (values above 1e-8 of the scale) is printed too.
SVG side: one panel per JSON panel (frame, bold name), axis titles "frequency [rad/s]" and "singular
value", decade tick labels; each curve a <g> whose <title> is "panel: label" with its polylines; every
drawn point lies where the decade ticks put (log10 w, log10 sigma) of the JSON (within 0.011 px, the
2-decimal rounding), and every value on the axis is drawn.
Usage: check_sigma.py FDI OUT.svg MODEL.toml [DESIGN.json] [BOUND=1e-9]   (exit 77 without NumPy)"""
import itertools
import json
import math
import re
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET

try:
    import numpy as np
except ImportError:
    sys.exit(77)

NS = "{http://www.w3.org/2000/svg}"


def evaluate(text, names):
    return float(eval(str(text).replace("^", "**"), {"__builtins__": {}}, dict(names)))


def parameters(toml, uncertain_values=None):
    """All parameter values; uncertain ones at `uncertain_values` (by name) or nominal."""
    raw = toml.get("parameters", {})
    names, pending, box = {"pi": math.pi}, dict(raw), {}
    for k, v in raw.items():
        if isinstance(v, dict):
            box[k] = (v["min"], v["max"])
    while pending:
        progress = False
        for k, v in list(pending.items()):
            try:
                if isinstance(v, dict):
                    names[k] = (uncertain_values or {}).get(k, v["nominal"])
                else:
                    names[k] = evaluate(v, names)
            except NameError:
                continue
            del pending[k]
            progress = True
        if not progress:
            raise SystemExit(f"cannot evaluate parameters {sorted(pending)}")
    return names, box


def plant(toml, uncertain_values=None):
    """A, and per group (B_g, D_g), and C, from the file's matrices and [[faults]]."""
    p, _ = parameters(toml, uncertain_values)
    n, ny = len(toml.get("states", [])), len(toml["outputs"])
    inputs = toml.get("inputs", {})
    mats = toml.get("matrices", {})

    def matrix(key, rows, cols):
        if key not in mats:
            return np.zeros((rows, cols))
        return np.array([[evaluate(e, p) for e in row] for row in mats[key]], dtype=float).reshape(rows, cols)

    if "E" in mats or "transfer" in toml:
        sys.exit(77)  # not needed for the plants checked here
    A, C = matrix("A", n, n), matrix("C", ny, n)
    groups = {}
    for g in ("u", "d", "w", "f"):
        m = len(inputs.get(g, []))
        groups[g] = [matrix("B" + g, n, m), matrix("D" + g, ny, m)]
    Bu, Du = groups["u"]
    for f in toml.get("faults", []):
        j = inputs["f"].index(f["name"])
        if "sensor" in f:
            groups["f"][1][toml["outputs"].index(f["sensor"]), j] += 1.0
        if "actuator" in f:
            k = inputs["u"].index(f["actuator"])
            groups["f"][0][:, j] += Bu[:, k]
            groups["f"][1][:, j] += Du[:, k]
    return A, C, groups


def response(A, B, C, D, w, ts=0.0):
    """C (l I - A)^-1 B + D at l = jw, or at l = exp(jw ts) for a discrete system."""
    s = np.exp(1j * w * ts) if ts > 0 else 1j * w
    if A.shape[0] == 0:
        return D.astype(complex)
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D


def zoh(A, groups, ts):
    """The groups' (B, D) and A discretized by a zero-order hold at ts (SciPy's cont2discrete)."""
    from scipy.signal import cont2discrete
    names = list(groups)
    B = np.hstack([groups[g][0] for g in names])
    Ad, Bd, _, _, _ = cont2discrete((A, B, np.zeros((0, A.shape[0])), np.zeros((0, B.shape[1]))), ts, method="zoh")
    out, k = {}, 0
    for g in names:
        m = groups[g][0].shape[1]
        out[g] = [Bd[:, k:k + m], groups[g][1]]
        k += m
    return Ad, out


def sv(M):
    return np.linalg.svd(M, compute_uv=False) if M.size else np.zeros(0)


def check_curves(j, toml, design):
    freqs = np.array(j["freqs"])
    A, C, groups = plant(toml)
    inputs = toml.get("inputs", {})
    worst_scaled, worst_rel, count = 0.0, 0.0, 0

    def compare(got, want, scale):
        nonlocal worst_scaled, worst_rel, count
        got = np.array([math.inf if v is None else v for v in got])
        if len(got) != len(want):
            raise SystemExit(f"{len(got)} singular values, NumPy has {len(want)}")
        d = np.abs(got - want)
        worst_scaled = max(worst_scaled, float(np.max(d)) / max(scale, 1e-300))
        big = np.abs(want) > 1e-8 * scale  # values at rounding level have no relative accuracy
        if np.any(big):
            worst_rel = max(worst_rel, float(np.max(d[big] / np.abs(want[big]))))
        count += len(want)

    if design is None:
        for panel in j["panels"]:
            for c in panel["curves"]:
                B, D = groups[c["map"][1]]
                for i, w in enumerate(freqs):
                    want = sv(response(A, B, C, D, w))
                    compare([row[i] for row in c["sigma"]], want, want[0] if want.size else 1.0)
        return worst_scaled, worst_rel, count

    outputs, controls = toml["outputs"], inputs.get("u", [])
    _, box = parameters(toml)
    vertices = [dict(zip(box, v)) for v in itertools.product(*box.values())] if box else []
    vertex_plants = [plant(toml, v) for v in vertices]
    gens = {g["name"]: g for g in design["residual_generators"]}
    for panel in j["panels"]:
        g = gens[panel["name"]]
        QA, QB, QC, QD = (np.array(g[k], dtype=float) for k in ("A", "B", "C", "D"))
        QA, QC = QA.reshape(g["order"], g["order"]), QC.reshape(-1, g["order"])
        ts = g["ts"] or 0.0
        PA, pgroups = A, groups
        if ts > 0:  # a discrete generator of the continuous model: the model by the design's method
            if design["discretization"]["method"] != "zoh" or toml.get("domain", "continuous") != "continuous":
                sys.exit(77)
            PA, pgroups = zoh(A, groups, ts)
            if any(c["map"] == "leak" for c in panel["curves"]):
                raise SystemExit(f"{g['name']}: a leak curve for a discrete generator of a continuous model")

        def reads(G, Ucols):
            """[G; U] with rows in the order of Q's inputs (outputs by name, controls by name)."""
            return np.vstack([G[outputs.index(n)] if n in outputs else Ucols[controls.index(n)] for n in g["inputs"]])

        for i, w in enumerate(freqs):
            Qw = response(QA, QB, QC, QD, w, ts)
            nq = np.linalg.norm(Qw, 2)
            for c in panel["curves"]:
                if c["map"] == "leak":
                    best, scale = 0.0, 0.0
                    for (vA, vC, vg) in vertex_plants:
                        Gud = np.hstack([response(vA, vg[k][0], vC, vg[k][1], w) for k in ("u", "d")])
                        Iud = np.hstack([np.eye(len(controls)), np.zeros((len(controls), vg["d"][0].shape[1]))])
                        M = reads(Gud, Iud)
                        best = max(best, sv(Qw @ M)[0])
                        scale = max(scale, nq * np.linalg.norm(M, 2))
                    compare([c["sigma"][0][i]], np.array([best]), scale)
                    continue
                group = {"Rf": "f", "Rw": "w", "Rd": "d"}[c["map"]]
                B, D = pgroups[group]
                if c["map"] == "Rf":
                    k = inputs["f"].index(c["input"])
                    B, D = B[:, [k]], D[:, [k]]
                M = reads(response(PA, B, C, D, w, ts), np.zeros((len(controls), B.shape[1])))
                compare([row[i] for row in c["sigma"]], sv(Qw @ M), nq * np.linalg.norm(M, 2))
    return worst_scaled, worst_rel, count


def decade_of(e):
    """The exponent k of a tick label "10^k" (tspan), "10" or "1"."""
    sup = e.find(NS + "tspan")
    if sup is not None:
        return int(sup.text)
    return {"1": 0, "10": 1}[e.text]


def check_svg(path, j):
    root = ET.parse(path).getroot()
    panels, cur = [], None
    for e in root:
        tag = e.tag.replace(NS, "")
        if tag == "rect" and e.get("stroke") == "#333":
            cur = {"x": [], "y": [], "texts": [], "groups": [], "bottom": float(e.get("y")) + float(e.get("height"))}
            panels.append(cur)
        elif cur is None:
            continue
        elif tag == "text":
            text = "".join(e.itertext())
            cur["texts"].append(text)
            if e.get("text-anchor") == "end" and e.get("font-size") is None:
                cur["y"].append((decade_of(e), float(e.get("y")) - 4))
            elif e.get("text-anchor") == "middle" and re.fullmatch(r"10?-?\d*", text):
                cur["x"].append((decade_of(e), float(e.get("x"))))
        elif tag == "g":
            cur["groups"].append(e)
    if len(panels) != len(j["panels"]):
        raise SystemExit(f"{path}: {len(panels)} panels, the JSON has {len(j['panels'])}")
    freqs = np.log10(np.array(j["freqs"]))
    points = 0
    for p, jp in zip(panels, j["panels"]):
        for need in ("frequency [rad/s]", "singular value", jp["name"]):
            if need not in p["texts"]:
                raise SystemExit(f"{path}: panel {jp['name']}: no text '{need}'")
        if len(p["x"]) < 2 or len(p["y"]) < 2:
            raise SystemExit(f"{path}: panel {jp['name']}: fewer than two decade ticks on an axis")
        # pixel = a + b * decade, from the tick labels
        (kx0, x0), (kx1, x1) = p["x"][0], p["x"][-1]
        (ky0, y0), (ky1, y1) = p["y"][0], p["y"][-1]
        bx, by = (x1 - x0) / (kx1 - kx0), (y1 - y0) / (ky1 - ky0)
        lo = ky0 + (p["bottom"] - y0) / by - 1e-6  # the decade at the frame's bottom edge
        if len(p["groups"]) != len(jp["curves"]):
            raise SystemExit(f"{path}: panel {jp['name']}: {len(p['groups'])} curves, the JSON has {len(jp['curves'])}")
        for g, c in zip(p["groups"], jp["curves"]):
            title = g.find(NS + "title").text
            if title != f"{jp['name']}: {c['label']}":
                raise SystemExit(f"{path}: curve titled '{title}', expected '{jp['name']}: {c['label']}'")
            lines = g.findall(NS + "polyline")
            drawn = 0
            for line in lines:
                for pt in line.get("points").split():
                    x, y = map(float, pt.split(","))
                    i = int(np.argmin(np.abs(x0 + bx * (freqs - kx0) - x)))
                    if abs(x0 + bx * (freqs[i] - kx0) - x) > 0.011:
                        raise SystemExit(f"{path}: {title}: a point at x = {x} is at no frequency")
                    ys = [y0 + by * (math.log10(row[i]) - ky0) for row in c["sigma"] if row[i] and row[i] > 0]
                    if not any(abs(v - y) <= 0.011 for v in ys):
                        raise SystemExit(f"{path}: {title}: the point ({x}, {y}) is not at a singular value of the JSON")
                    drawn += 1
            on_axis = sum(1 for row in c["sigma"] for v in row if v is not None and v > 0 and math.log10(v) >= lo)
            if drawn != on_axis:
                raise SystemExit(f"{path}: {title}: {drawn} points drawn, {on_axis} values on the axis")
            points += drawn
    return len(panels), points


def main():
    fdi, svg, model = sys.argv[1], sys.argv[2], sys.argv[3]
    rest = sys.argv[4:]
    design_path = rest.pop(0) if rest and rest[0].endswith(".json") else None
    bound = float(rest[0]) if rest else 1e-9
    cmd = [fdi, "plot", "--sigma"] + ([design_path] if design_path else []) + [model, "-o", svg, "--json"]
    j = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    with open(model, "rb") as f:
        toml = tomllib.load(f)
    design = json.load(open(design_path)) if design_path else None
    scaled, rel, count = check_curves(j, toml, design)
    panels, points = check_svg(svg, j)
    print(f"{design_path or model}: {count} singular values at {len(j['freqs'])} frequencies in "
          f"[{j['w_min']:.4g}, {j['w_max']:.4g}] rad/s; worst difference to NumPy {scaled:.3g} of the scale "
          f"({rel:.3g} of the value); SVG: {panels} panels, {points} points where the JSON puts them")
    return 0 if scaled <= bound else 1


if __name__ == "__main__":
    sys.exit(main())
