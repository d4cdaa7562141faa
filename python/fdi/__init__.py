"""fdi: model-based fault detection and isolation, the design engine and the runtime from Python.

The compiled extension fdi._fdi binds the C++ library (the same functions the `fdi` command calls);
this package re-exports it with Python keywords and adds the exception classes:

    import fdi
    model = fdi.Model.load("designs/vehicle/model.toml")
    S = fdi.signatures(model)                        # the 67 achievable signatures, 0/1 lists
    d = fdi.design(model, faults=["f_r"], decouple=["f_ay"], ts=0.01)
    out = fdi.Runtime(d).run(samples)                # samples: k x len(runtime.signals)
    [(e.kind, e.time) for e in out.events]

Errors: fdi.InputError (.file, .key, .problem) for bad input in a file, fdi.NumericalError for a
numerical outcome; ValueError for misuse of the API (wrong shapes, unknown names).
"""

import json

from ._errors import Error, InputError, NumericalError
from . import _fdi
from ._fdi import (AchievableSignatures, Design, Event, Model, ResidualGenerator, RunOutput, Runtime,
                   Selection, StateSpace, StepOutput)

__all__ = ["Error", "InputError", "NumericalError", "Model", "StateSpace", "Signatures", "signatures",
           "Design", "ResidualGenerator", "design", "Selection", "select", "Runtime", "RunOutput", "StepOutput", "Event",
           "AchievableSignatures"]


def _toml_matrix(M):
    return "[" + ", ".join("[" + ", ".join(repr(float(x)) for x in row) + "]" for row in M) + "]"


def _from_matrices(A, B=None, C=None, D=None, E=None, groups=None, names=None, ts=0.0, name="from_matrices"):
    """A model from numbers: E x' = A x + B v, y = C x + D v (x[k+1] with ts > 0), the columns of B and D split
    into the groups 'u', 'd', 'w', 'f' by groups = {group: [column indices]} (default: every column 'u');
    names = {"states": [...], "outputs": [...], "inputs": [one per column]} (defaults x1.., y1.., and u1.., d1..,
    w1.., f1.. by group). The model orders its inputs u, d, w, f (state_space().inputs). It is written as an
    fdi-model/1 text with every number in its shortest exact form and parsed by Model.parse, so it is checked
    as a model file is; ValueError for shapes, groups, names or numbers that are not finite."""
    import numpy as np

    def mat(x, rows, cols, what):
        x = np.zeros((rows, cols)) if x is None else np.asarray(x, dtype=float)
        if x.shape != (rows, cols):
            raise ValueError(f"{what}: shape {x.shape}, expected {(rows, cols)}")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"{what}: entries must be finite")
        return x

    if C is None:
        raise ValueError("C: required (the measured outputs)")
    n, p = np.shape(A)[0], np.shape(C)[0]
    m = np.shape(B)[1] if B is not None else (np.shape(D)[1] if D is not None else 0)
    A, C, B, D = mat(A, n, n, "A"), mat(C, p, n, "C"), mat(B, n, m, "B"), mat(D, p, m, "D")
    groups = {"u": list(range(m))} if groups is None else {g: [int(i) for i in c] for g, c in groups.items()}
    if set(groups) - set("udwf"):
        raise ValueError(f"groups: unknown group(s) {sorted(set(groups) - set('udwf'))} (u, d, w, f)")
    cols = sorted(i for c in groups.values() for i in c)
    if cols != list(range(m)):
        raise ValueError(f"groups: every column of B and D (0..{m - 1}) exactly once, found {cols}")
    names = dict(names or {})
    states = list(names.get("states", [f"x{i + 1}" for i in range(n)]))
    outputs = list(names.get("outputs", [f"y{i + 1}" for i in range(p)]))
    inputs = names.get("inputs")
    if inputs is None:
        inputs = [""] * m
        for g, c in groups.items():
            for k, i in enumerate(c):
                inputs[i] = f"{g}{k + 1}"
    inputs = list(inputs)
    for what, lst, size in (("states", states, n), ("outputs", outputs, p), ("inputs", inputs, m)):
        if len(lst) != size:
            raise ValueError(f"names['{what}']: {len(lst)} names for {size}")
    text = [f'format = "fdi-model/1"', f"name = {json.dumps(name)}",
            'domain = "discrete"' if ts > 0 else 'domain = "continuous"']
    if ts > 0:
        text.append(f"ts = {float(ts)!r}")
    text += [f"states = {json.dumps(states)}", f"outputs = {json.dumps(outputs)}", "[inputs]"]
    text += [f"{g} = {json.dumps([inputs[i] for i in groups[g]])}" for g in "udwf" if groups.get(g)]
    text += ["[matrices]", f"A = {_toml_matrix(A)}", f"C = {_toml_matrix(C)}"]
    if E is not None:
        text.append(f"E = {_toml_matrix(mat(E, n, n, 'E'))}")
    for g in "udwf":
        if groups.get(g):
            text.append(f"B{g} = {_toml_matrix(B[:, groups[g]])}")
            text.append(f"D{g} = {_toml_matrix(D[:, groups[g]])}")
    return Model.parse("\n".join(text) + "\n", "(from_matrices)")


Model.from_matrices = staticmethod(_from_matrices)


class Signatures(list):
    """The achievable signatures: a list of 0/1 lists (one per signature, one entry per fault of
    .faults), sorted as `fdi signatures` prints them (more ones first, then lexicographically
    descending), with .faults, .nullspace_dim (the dimension of the reduced system that produced
    each) and .nodes_visited."""

    def __init__(self, result):
        super().__init__(result.signatures)
        self.faults = list(result.faults)
        self.nullspace_dim = list(result.nullspace_dim)
        self.nodes_visited = result.nodes_visited

    @property
    def signatures(self):
        return list(self)


def signatures(model, strong=False, freqs=None, fdtol=0.0, fdgaintol=0.0):
    """Every fault signature achievable by exact decoupling of the control inputs u and the
    disturbances d (the S matrix of Ho & Ossmann 2014, by recursive decoupling: the nullspace of
    [Gu Gd; I 0], then of each reduced system with one more fault decoupled); as
    `fdi signatures MODEL --json`'s "signatures".

    strong: the fault gains must be at least fdgaintol (relative, default 0.01) at the frequencies
    `freqs` [rad/s] (default DC); fdtol: the relative zero test of a fault-to-residual map (default
    1e-4). fdi.InputError when the model has no faults."""
    return Signatures(_fdi.signatures(model, strong=strong, freqs=list(freqs or []), fdtol=fdtol,
                                      fdgaintol=fdgaintol))


def design(model, faults=None, decouple=None, exclusive=False, structure=None, method="exact", poles=None,
           sdeg=0.0, strong=False, freqs=None, fdtol=0.0, fdgaintol=0.0, ts=0.0, discretization="zoh",
           prewarp=0.0):
    """Exact residual generators of least order (Ho & Ossmann 2014, sec. III; Varga 2017,
    Procedure EFD): a minimal proper left nullspace basis of [Gu Gd Gf,dec; I 0 0], a simple
    basis with nested poles, the least order nu* that detects the faults, a combination of the
    rows realized with order nu*, the smallest detected fault gain scaled to 1. As `fdi design`:

      faults     the faults to detect (default: every fault not decoupled);
      decouple   the faults to decouple exactly; exclusive=True decouples every fault not in faults;
      structure  rows of 0/1 (a structure matrix, e.g. fdi.signatures(model)): one generator per
                 row (rows that cannot be designed are listed in .not_designed);
      poles      residual poles (complex numbers; default all at sdeg: -1, or 0.5 in discrete time);
      strong     strong detectability at freqs [rad/s] (default DC), with fdtol and fdgaintol;
      ts         the export sample time [s] (needed for a continuous model to be run or written),
                 discretization "zoh" or "tustin" (with prewarp [rad/s]).

    Returns an fdi.Design: .generators (each with .Q, .Rf, .signature, .order, the certificate
    .decoupling_residual), .write(path) writes the design file, fdi.Runtime(design) runs it.
    fdi.NumericalError when no generator exists (the message says why)."""
    if method not in ("exact", "nullspace"):
        raise ValueError(f"method: only 'exact' (the nullspace method) is bound, found {method!r}")
    args = {"faults": faults, "decouple": decouple, "exclusive": exclusive, "structure": structure, "poles": poles,
            "sdeg": sdeg, "strong": strong, "freqs": freqs, "fdtol": fdtol, "fdgaintol": fdgaintol, "ts": ts,
            "discretization": discretization, "prewarp": prewarp}
    defaults = {"exclusive": False, "sdeg": 0.0, "strong": False, "fdtol": 0.0, "fdgaintol": 0.0, "ts": 0.0,
                "discretization": "zoh", "prewarp": 0.0}
    shown = ", ".join(f"{k}={v!r}" for k, v in args.items() if v is not None and v != defaults.get(k))
    command = f"fdi.design({model.source!r}" + (", " + shown if shown else "") + ") (Python)"
    return _fdi.design(model, faults=list(faults or []), decouple=list(decouple or []), exclusive=exclusive,
                       structure=[list(r) for r in (structure or [])], poles=[complex(p) for p in (poles or [])],
                       sdeg=sdeg, strong=strong, freqs=list(freqs or []), fdtol=fdtol, fdgaintol=fdgaintol,
                       ts=ts, discretization=discretization, prewarp=prewarp, command=command)


def select(model, output_scale=None, poles=None, sdeg=0.0, rank="gamma", threads=1, seed=1, budget=300, polish=60,
           grid=3, tune_budget=200, ts=0.0):
    """The residual selection of Ho & Ossmann 2014 (sec. III.C), as `fdi select`: every achievable
    signature designed at the nominal point (least-order exact generators), its robustness gamma =
    max over the parameter box of the uncertainty-to-residual H-inf norm (NLopt: budget, polish,
    grid), the ranking (rank "gamma", or "margin": the detection margin min_j |R_fj(0)| / gamma),
    redundancy removal, the fault isolation matrix with partial firing, and the BOBYQA tuning of
    the selected generators (tune_budget evaluations each; 0: none). output_scale normalises the
    faults (one positive value per output, sec. IV.C); poles/sdeg as for design; threads do not
    change the result. ts is the export sample time of .design.

    Returns an fdi.Selection: .design (an fdi.Design of the selected generators r1, r2, ...),
    .selected, .ranking, .removed (candidate indices), .signatures, .gamma, .status, .margin (per
    candidate), .isolation (faults x faults, 0/1) and .isolability_classes. The ranking by the
    noise-aware margin of a scenario is `fdi select --rank noise-margin` (not bound here)."""
    shown = ", ".join(f"{k}={v!r}" for k, v in (("output_scale", output_scale), ("poles", poles), ("sdeg", sdeg),
                                                ("rank", rank), ("seed", seed), ("budget", budget),
                                                ("polish", polish), ("grid", grid), ("tune_budget", tune_budget),
                                                ("ts", ts))
                      if v is not None and v != {"sdeg": 0.0, "rank": "gamma", "seed": 1, "budget": 300,
                                                  "polish": 60, "grid": 3, "tune_budget": 200, "ts": 0.0}.get(k))
    command = f"fdi.select({model.source!r}" + (", " + shown if shown else "") + ") (Python)"
    return _fdi.select(model, output_scale=[float(v) for v in (output_scale or [])],
                       poles=[complex(p) for p in (poles or [])], sdeg=sdeg, rank=rank, threads=threads, seed=seed,
                       budget=budget, polish=polish, grid=grid, tune_budget=tune_budget, ts=ts, command=command)
