"""fdi.select against `fdi select` on the vehicle (Ho & Ossmann 2014) with a small budget: the
same candidates, gammas, ranking, selected set and isolation matrix as the command's --json, the
same generators in the design file, and the isolation matrix recomputed here from the selected
generators' signatures (a fault pair is isolable when some selected residual fires for one and not
the other)."""

import json
import math

import numpy as np

import fdi
from conftest import cli_json

OPTS = {"budget": 40, "polish": 0, "tune_budget": 0}
CLI_OPTS = ["--budget", "40", "--polish", "0", "--tune-budget", "0"]


def test_select_equals_fdi_select(vehicle, tmp_path):
    sel = fdi.select(vehicle, threads=2, **OPTS)
    out = tmp_path / "cli.json"
    cli = cli_json("select", vehicle.source, *CLI_OPTS, "--threads", "2", "-o", out)
    assert sel.faults == cli["faults"]
    assert sel.selected == cli["selected"]
    assert sel.ranking == cli["ranking"]
    assert sel.isolation == cli["isolation_matrix"]
    assert sel.isolability_classes == cli["isolability_classes"]
    assert len(sel.signatures) == len(cli["candidates"]) == 67
    compared = 0
    for k, c in enumerate(cli["candidates"]):
        g = c.get("gamma")
        if g is None or (isinstance(g, float) and math.isnan(g)):
            continue
        assert sel.gamma[k] == g or abs(sel.gamma[k] - g) <= 1e-12 * abs(g)
        compared += 1
    assert compared >= 50
    # the generators written are the command's, matrix for matrix
    path = tmp_path / "py.json"
    sel.design.write(path)
    mine = json.loads(path.read_text())["residual_generators"]
    theirs = json.loads(out.read_text())["residual_generators"]
    assert len(mine) == len(theirs) == len(sel.selected)
    for a, b in zip(mine, theirs):
        for key in ("name", "A", "B", "C", "D", "inputs", "signature"):
            assert a.get(key) == b.get(key), key


def test_isolation_matrix_is_that_of_the_selected_signatures(vehicle):
    sel = fdi.select(vehicle, **OPTS)
    S = np.array([g.signature for g in sel.design.generators])
    nf = len(sel.faults)
    for i in range(nf):
        for j in range(nf):
            assert sel.isolation[i][j] == int(bool(np.all(S[:, j] <= S[:, i]))), (i, j)


def test_select_misuse(vehicle):
    import pytest
    with pytest.raises(ValueError):
        fdi.select(vehicle, rank="noise-margin")
    with pytest.raises(ValueError):
        fdi.select(vehicle, poles=[1.0])
    with pytest.raises(ValueError):
        fdi.select(vehicle, threads=0)
