"""fdi.Model, Model.state_space and fdi.signatures against the model's equations and `fdi signatures --json`."""

import glob
import os
import subprocess
import sys

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, ROOT, cli_json

MODELS = sorted(glob.glob(os.path.join(DESIGNS, "*", "model*.toml")) + [os.path.join(DESIGNS, "dc_motor", "parity.toml")])


def test_readme_command_prints_67():
    # The acceptance command, run as the README says (from the repository, PYTHONPATH to the build tree).
    cmd = "import fdi; m = fdi.Model.load('designs/vehicle/model.toml'); print(len(fdi.signatures(m)))"
    p = subprocess.run([sys.executable, "-c", cmd], cwd=ROOT, capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "67\n"


@pytest.mark.parametrize("path", MODELS, ids=lambda p: os.path.relpath(p, DESIGNS))
def test_signatures_equal_the_cli(path):
    m = fdi.Model.load(path)
    s = fdi.signatures(m)
    j = cli_json("signatures", path)
    assert s == j["signatures"]
    assert s.faults == j["faults"] == m.faults
    assert s.nullspace_dim == j["nullspace_dim"]
    assert s.nodes_visited == j["nodes_visited"]
    assert all(set(row) <= {0, 1} and len(row) == len(m.faults) for row in s)


def test_strong_signatures_equal_the_cli():
    path = os.path.join(DESIGNS, "vehicle", "model.toml")
    s = fdi.signatures(fdi.Model.load(path), strong=True, freqs=[0.0, 1.0])
    j = cli_json("signatures", path, "--strong", "--freq", "0,1")
    assert s == j["signatures"] and len(s) == j["count"]


def vehicle_A(m, cF, cR, lF=1.2, lR=1.2, Jz=1692.0, v=10.0):
    # Ho & Ossmann 2014, the single-track model (eqs. 10-16), written out here from the paper.
    return np.array([[-(cF + cR) / (m * v), (cR * lR - cF * lF) / (m * v * v) - 1.0],
                     [(cR * lR - cF * lF) / Jz, -(cF * lF ** 2 + cR * lR ** 2) / (Jz * v)]])


def test_state_space_has_the_documented_shapes_and_names(vehicle):
    g = vehicle.state_space()
    n, p = len(vehicle.states), len(vehicle.outputs)
    groups = {k: vehicle.inputs(k) for k in "udwf"}
    m = sum(len(v) for v in groups.values())
    assert (g.A.shape, g.E.shape, g.B.shape, g.C.shape, g.D.shape) == ((n, n), (n, n), (n, m), (p, n), (p, m))
    assert g.states == vehicle.states and g.outputs == vehicle.outputs
    assert g.inputs == groups["u"] + groups["d"] + groups["w"] + groups["f"]
    assert g.input_groups == {k: v for k, v in groups.items() if v}
    for k, names in g.input_groups.items():
        assert [g.inputs[i] for i in g.input_indices(k)] == names
    assert g.ts == 0.0 and not g.is_discrete and not g.is_descriptor
    np.testing.assert_array_equal(g.E, np.eye(n))
    assert all(isinstance(x, np.ndarray) and x.dtype == np.float64 for x in (g.A, g.B, g.C, g.D))


def test_state_space_at_points_of_the_box(vehicle):
    assert vehicle.uncertain == ["m", "cF", "cR"]
    np.testing.assert_array_equal(vehicle.nominal, [1175.0, 63000.0, 54000.0])
    np.testing.assert_array_equal(vehicle.lower, [1057.5, 56700.0, 48600.0])
    np.testing.assert_array_equal(vehicle.upper, [1292.5, 69300.0, 59400.0])
    np.testing.assert_allclose(vehicle.state_space().A, vehicle_A(1175.0, 63000.0, 54000.0), rtol=1e-14)
    np.testing.assert_allclose(vehicle.state_space({"m": 1200.0}).A, vehicle_A(1200.0, 63000.0, 54000.0), rtol=1e-14)
    np.testing.assert_allclose(vehicle.at([1100.0, 60000.0, 50000.0]).A, vehicle_A(1100.0, 60000.0, 50000.0), rtol=1e-14)
    assert vehicle.parameters["Mz_w"] == pytest.approx(0.75 / (1692.0 * 0.27), rel=1e-15)
    with pytest.raises(ValueError, match="params: 'v' is not an uncertain parameter"):
        vehicle.state_space({"v": 12.0})
    with pytest.raises(ValueError, match="params: 2 values for the 3 uncertain parameters"):
        vehicle.at([1.0, 2.0])


def test_from_matrices_is_the_model_of_its_numbers(vehicle):
    G = vehicle.state_space()
    m = fdi.Model.from_matrices(G.A, B=G.B, C=G.C, D=G.D, groups={g: G.input_indices(g) for g in G.input_groups},
                                names={"states": G.states, "outputs": G.outputs, "inputs": G.inputs})
    H = m.state_space()
    for k in "AEBCD":
        assert np.array_equal(getattr(H, k), getattr(G, k)), k  # bit for bit: the numbers written exactly
    assert (H.states, H.outputs, H.inputs, H.input_groups) == (G.states, G.outputs, G.inputs, G.input_groups)
    assert fdi.signatures(m) == fdi.signatures(vehicle)
    # Columns given in any order are sorted into u, d, w, f; a discrete model keeps its ts.
    d = fdi.Model.from_matrices([[0.5]], B=[[1.0, 2.0]], C=[[1.0]], D=[[0.0, 3.0]], groups={"f": [0], "u": [1]}, ts=0.1)
    H = d.state_space()
    assert H.inputs == ["u1", "f1"] and d.faults == ["f1"] and H.ts == 0.1
    np.testing.assert_array_equal(H.B, [[2.0, 1.0]])
    np.testing.assert_array_equal(H.D, [[3.0, 0.0]])
    with pytest.raises(ValueError, match="B: shape"):
        fdi.Model.from_matrices([[0.5]], B=[[1.0], [2.0]], C=[[1.0]])
    with pytest.raises(ValueError, match="groups: every column"):
        fdi.Model.from_matrices([[0.5]], B=[[1.0, 2.0]], C=[[1.0]], groups={"u": [0]})
    with pytest.raises(ValueError, match="finite"):
        fdi.Model.from_matrices([[np.nan]], C=[[1.0]])
    with pytest.raises(fdi.InputError):  # a name the model file rules refuse
        fdi.Model.from_matrices([[0.5]], C=[[1.0]], names={"states": ["1x"]})
