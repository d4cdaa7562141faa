"""fdi.design's rdim / atol / rtol / hdesign keywords are `fdi design --rdim/--atol/--rtol/--hdesign`
(CONTRACTS section 9): the design file written equals the one the command writes for the same
options (provenance aside), Design.hdesign equals --json's per-generator "hdesign", and an H given
back (a matrix for one design, one per row for a bank) designs what --hdesign designs. Bad values
are ValueErrors naming the keyword, where the command exits 2 naming the option."""

import json
import os

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, ROOT, run_cli

DATA = os.path.join(ROOT, "tests", "cli", "data")
PLANT = os.path.join(DATA, "plant.toml")
BANK_SPEC = os.path.join(DATA, "plant_bank_spec.json")


def cli_design(tmp_path, model, *opts):
    out = tmp_path / "cli.json"
    stdout, _ = run_cli("design", model, *opts, "--json", "-o", out)
    doc = json.loads(out.read_text())
    doc.pop("provenance")
    return json.loads(stdout), doc


def py_file(d, tmp_path):
    d.write(tmp_path / "py.json")
    doc = json.loads((tmp_path / "py.json").read_text())
    doc.pop("provenance")
    return doc


def same_h(py, cli):
    assert len(py) == len(cli)
    for H, G in zip(py, cli):
        assert np.array_equal(H, np.array(G["hdesign"], dtype=float)), (H, G["hdesign"])


@pytest.mark.parametrize("opts,kw", [
    (["--rdim", "2"], {"rdim": 2}),
    (["--atol", "1e-9", "--rtol", "1e-10"], {"atol": 1e-9, "rtol": 1e-10}),
])
def test_rdim_and_tolerances_equal_the_cli(tmp_path, opts, kw):
    m = fdi.Model.load(PLANT)
    rep, doc = cli_design(tmp_path, PLANT, *opts, "--ts", "0.01")
    d = fdi.design(m, ts=0.01, **kw)
    assert py_file(d, tmp_path) == doc
    same_h(d.hdesign, rep["generators"])
    if "rdim" in kw:
        assert doc["residual_generators"][0]["outputs"] == 2
        assert d.hdesign[0].shape[0] == 2


def test_transfer_model_designs_on_the_cli_plant(tmp_path):
    # A transfer-function model: fdi.design and fdi.signatures use the plant `fdi design` and
    # `fdi signatures` use (design_plant: the minimal realization), so the design file is the CLI's.
    tf = os.path.join(DATA, "transfer", "varga_ex5_4_tf.toml")
    m = fdi.Model.load(tf)
    _, doc = cli_design(tmp_path, tf)
    assert py_file(fdi.design(m), tmp_path) == doc
    S = json.loads(run_cli("signatures", tf, "--json")[0])
    assert fdi.signatures(m) == S["signatures"]


def test_hdesign_round_trip_equals_the_cli(tmp_path):
    # One design: the H that --json reports, given back through a file (CLI) and as a matrix (Python).
    m = fdi.Model.load(PLANT)
    rep, _ = cli_design(tmp_path, PLANT, "--rdim", "2", "--ts", "0.01")
    H = np.array(rep["generators"][0]["hdesign"])
    hfile = tmp_path / "H.json"
    hfile.write_text(json.dumps({"H": H.tolist()}))
    rep2, doc = cli_design(tmp_path, PLANT, "--hdesign", hfile, "--ts", "0.01")
    d = fdi.design(m, ts=0.01, hdesign=H)
    assert py_file(d, tmp_path) == doc
    same_h(d.hdesign, rep2["generators"])


def test_bank_hdesign_one_matrix_per_row(tmp_path):
    vehicle = fdi.Model.load(os.path.join(DESIGNS, "vehicle", "model.toml"))
    S = fdi.signatures(vehicle)
    rows = [S[0], S[1]]
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"faults": S.faults, "signatures": rows}))
    rep, _ = cli_design(tmp_path, vehicle.source, "--spec", spec, "--ts", "0.01")
    Hs = [np.array(g["hdesign"]) for g in rep["generators"]]
    hfile = tmp_path / "H.json"
    hfile.write_text(json.dumps({"rows": [H.tolist() for H in Hs]}))
    rep2, doc = cli_design(tmp_path, vehicle.source, "--spec", spec, "--hdesign", hfile, "--ts", "0.01")
    d = fdi.design(vehicle, structure=rows, ts=0.01, hdesign=Hs)
    assert py_file(d, tmp_path) == doc
    same_h(d.hdesign, rep2["generators"])
    assert [g.signature for g in d.generators] == rows


def test_bad_values_are_value_errors():
    m = fdi.Model.load(PLANT)
    with pytest.raises(ValueError, match="rdim: must be at least 1"):
        fdi.design(m, rdim=-1)
    with pytest.raises(ValueError, match="atol: must be a finite number >= 0"):
        fdi.design(m, atol=-1.0)
    with pytest.raises(ValueError, match=r"rtol: must be in \[0, 1\)"):
        fdi.design(m, rtol=1.0)
    with pytest.raises(ValueError, match="rdim: 2 exceeds the dimension 1 of the left nullspace of row 2"):
        fdi.design(m, structure=[[1, 1], [1, 0]], rdim=2)
    with pytest.raises(ValueError, match="hdesign: 1 matrices; expected 2"):
        fdi.design(m, structure=[[1, 1], [1, 0]], hdesign=[np.ones((1, 1))])
    with pytest.raises(ValueError, match="hdesign"):
        fdi.design(m, hdesign=np.ones((1, 7)))  # more columns than basis rows
    with pytest.raises(ValueError, match="rdim: 1 differs from the 2 rows of hdesign"):
        fdi.design(m, rdim=1, hdesign=np.eye(2))
