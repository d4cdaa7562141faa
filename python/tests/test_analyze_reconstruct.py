"""fdi.analyze and fdi.reconstruct against `fdi analyze --json` / `fdi reconstruct --json` on every
model of designs/ (every key, numbers bit for bit), and by their defining properties, checked here
in NumPy: a pole is an eigenvalue of (A, E), the DC gain is D - C A^-1 B, an invariant zero makes
the system pencil lose rank; the observer's Tr is orthogonal with Tr F = [0; F2], A - L C1 is
Hurwitz, L = P^-1 C1' V^-1, and the observer's design file is the command's."""

import glob
import json
import os

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, ROOT, cli_json, compare_result, run_cli

MODELS = sorted(glob.glob(os.path.join(DESIGNS, "*", "model*.toml")) + [os.path.join(DESIGNS, "dc_motor", "parity.toml")])
TRANSFER = sorted(glob.glob(os.path.join(ROOT, "tests", "cli", "data", "transfer", "varga_*_tf.toml")))


@pytest.mark.parametrize("path", MODELS + TRANSFER, ids=lambda p: os.path.relpath(p, ROOT))
def test_analyze_equals_fdi_analyze(path):
    m = fdi.Model.load(path)
    a = fdi.analyze(m)
    cli = cli_json("analyze", path)
    # "realization" is a StateSpace here (its matrices compared below)
    assert compare_result(a, cli, skip=("realization", "hinf_reason")) >= 19
    assert (a.transfer is None) == ("transfer" not in cli)
    assert a.hinf_reason == cli.get("hinf_reason", {})
    if "realization" in cli:
        for k in "ABCDE":
            assert getattr(a.realization, k).tolist() == cli["realization"][k], k
        assert a.exact_order == cli["realization"]["exact_order"]
    assert isinstance(a.poles, np.ndarray) and a.poles.dtype == complex


@pytest.mark.parametrize("path", [p for p in MODELS if "pendulum" not in p],
                         ids=lambda p: os.path.relpath(p, DESIGNS))
def test_analyze_by_definition(path):
    m = fdi.Model.load(path)
    a, G = fdi.analyze(m), m.state_space()
    A, E, B, C, D = G.A, G.E, G.B, G.C, G.D
    for p in a.poles:  # det(p E - A) = 0: sigma_min relative to the pencil's size
        s = np.linalg.svd(p * E - A, compute_uv=False)
        assert s[-1] <= 1e-9 * max(1.0, s[0]), p
    for g, cols in ((g, G.input_indices(g)) for g in a.dcgain):
        if a.dcgain[g] is None:
            continue
        z = 1.0 if G.is_discrete else 0.0
        dc = C @ np.linalg.solve(z * E - A, B[:, cols]) + D[:, cols]
        assert np.allclose(a.dcgain[g], dc, rtol=1e-9, atol=1e-12 * max(1.0, np.abs(dc).max()))
        assert a.dcgain[g].shape == (len(G.outputs), len(cols))
    zeros = 0
    for g, cols in ((g, G.input_indices(g)) for g in a.zeros):
        n, rank = A.shape[0], a.normal_rank[g]
        for z0 in a.zeros[g]:  # the pencil [A - z E, B; C, D] drops below its normal rank n + rank
            s = np.linalg.svd(np.block([[A - z0 * E, B[:, cols]], [C, D[:, cols]]]), compute_uv=False)
            assert s[n + rank - 1] <= 1e-7 * s[0], (g, z0)
            zeros += 1
    assert zeros > 0 or "wheel_drive" not in path


PENDULUM = [os.path.join(DESIGNS, "pendulum", "model.toml"), os.path.join(DESIGNS, "pendulum", "model_phys.toml")]


@pytest.mark.parametrize("path", PENDULUM, ids=os.path.basename)
def test_reconstruct_equals_fdi_reconstruct(path, tmp_path):
    m = fdi.Model.load(path)
    r = fdi.reconstruct(m)
    cli = cli_json("reconstruct", path, "-o", tmp_path / "cli.json")
    # the solver's wall time differs from run to run
    assert compare_result(r, cli, skip=("file", "design", "seconds")) >= 25
    r.design.write(tmp_path / "py.json")
    py, theirs = (json.loads((tmp_path / f).read_text()) for f in ("py.json", "cli.json"))
    py.pop("provenance"), theirs.pop("provenance")
    assert py == theirs
    # the Runtime runs the observer: fhat of a fault-free, noise-free sample stream stays ~0
    rt = fdi.Runtime(r.design)
    assert rt.signals == m.outputs + m.inputs("u")
    out = rt.run(np.zeros((50, len(rt.signals))))
    assert np.all(out.fhat == 0.0)


def test_reconstruct_by_definition():
    m = fdi.Model.load(PENDULUM[0])
    G = m.state_space()
    r = fdi.reconstruct(m)
    F = G.D[:, G.input_indices("f")]
    p, q = F.shape
    Tr = r.Tr
    assert np.allclose(Tr @ Tr.T, np.eye(p), atol=1e-14)
    assert np.allclose((Tr @ F)[: p - q], 0, atol=1e-14)
    assert np.allclose((Tr @ F)[p - q:], r.F2, atol=1e-14)
    C1 = (Tr @ G.C)[: p - q]
    assert np.allclose(r.L, np.linalg.solve(r.P, C1.T @ np.linalg.inv(r.V)), rtol=1e-8, atol=1e-10 * np.abs(r.L).max())
    assert np.all(np.linalg.eigvals(G.A - r.L @ C1).real < 0)
    assert np.all(np.linalg.eigvalsh(r.P) > 0)
    assert r.hinf <= r.gamma_design * (1 + 1e-6) and r.verified
    assert r.y1 == ["thetadot_m", "xdot_m", "-x_m"] and r.y2 == ["-theta_m"]  # the paper's rows (Tan & Habib)


def test_reconstruct_options_equal_the_cli():
    m = fdi.Model.load(PENDULUM[0])
    r = fdi.reconstruct(m, V=[1, 1, 1], row_order=["x_m", "xdot_m", "thetadot_m"], margin=1e-3)
    cli = cli_json("reconstruct", m.source, "--V", "1,1,1", "--row-order", "x_m,xdot_m,thetadot_m", "--margin", "1e-3")
    compare_result(r, cli, skip=("file", "design", "seconds"))
    assert r.y1 == ["-x_m", "xdot_m", "thetadot_m"]
