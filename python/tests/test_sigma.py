"""fdi.plot_sigma (CONTRACTS.md section 12, issue 20 item 2): the curves and the SVG of
`fdi plot --sigma --json` / `-o` for the same inputs, bit for bit (the JSON prints doubles to round-trip),
with the documented shapes; bad input as fdi.InputError carrying the file and the key."""

import json
import os

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, run_cli


def as_json_number(x):
    return None if not np.isfinite(x) else float(x)


def same_curves(py, cli):
    assert list(py["freqs"]) == cli["freqs"]
    assert py["freqs"].shape == (len(cli["freqs"]),)
    for k in ("w_min", "w_max", "domain", "ts", "range_rule"):
        assert py[k] == cli[k], k
    assert len(py["panels"]) == len(cli["panels"])
    n = 0
    for p, c in zip(py["panels"], cli["panels"]):
        assert p["name"] == c["name"] and list(p["notes"]) == c["notes"]
        assert [x["label"] for x in p["curves"]] == [x["label"] for x in c["curves"]]
        for a, b in zip(p["curves"], c["curves"]):
            assert a["map"] == b["map"] and a["input"] == b["input"]
            assert a["sigma"].shape == (len(b["sigma"]), len(cli["freqs"]))
            assert [[as_json_number(v) for v in row] for row in a["sigma"]] == b["sigma"]
            n += a["sigma"].size
    return n


def test_design_curves_equal_the_cli(tmp_path):
    model = os.path.join(DESIGNS, "pendulum", "model.toml")
    design = tmp_path / "pendulum.json"
    run_cli("design", model, "-o", design)
    svg = tmp_path / "sigma.svg"
    cli = json.loads(run_cli("plot", "--sigma", design, model, "-o", svg, "--json")[0])
    py = fdi.plot_sigma(design, fdi.Model.load(model))
    assert same_curves(py, cli) == 3 * 400  # Rf f_theta, Rw, leak
    assert py["svg"] == svg.read_text()
    # An fdi.Design of the same generator gives the same curves.
    d = fdi.design(fdi.Model.load(model))
    assert same_curves(fdi.plot_sigma(d, model), cli) == 1200


def test_model_curves_equal_the_cli(tmp_path):
    model = os.path.join(DESIGNS, "vehicle", "model.toml")
    svg = tmp_path / "plant.svg"
    cli = json.loads(run_cli("plot", "--sigma", model, "--maps", "Gu,Gf", "--points", "50", "-o", svg, "--json")[0])
    py = fdi.plot_sigma(fdi.Model.load(model), maps=["Gu", "Gf"], points=50)
    assert same_curves(py, cli) == 2 * 4 * 50
    assert py["svg"] == svg.read_text()
    assert [p["curves"][0]["map"] for p in py["panels"]] == ["Gu", "Gf"]


def test_bad_input_names_the_file_and_key():
    model = os.path.join(DESIGNS, "vehicle", "model.toml")
    with pytest.raises(fdi.InputError) as e:
        fdi.plot_sigma(model, maps=["Gw"])
    assert e.value.file == model and e.value.key == "inputs.w"
    bad = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "cli", "data", "sigma_bad_input.json")
    with pytest.raises(fdi.InputError) as e:
        fdi.plot_sigma(bad, os.path.join(DESIGNS, "pendulum", "model.toml"))
    assert e.value.key == "residual_generators[0].inputs[0]"
    with pytest.raises(ValueError):
        fdi.plot_sigma(model, maps=["Gq"])
    # points: the cap of `fdi plot --sigma --points` (kMaxSigmaPoints), refused before any work.
    with pytest.raises(ValueError, match="points: 20000000 exceeds the limit of 100000 frequencies"):
        fdi.plot_sigma(model, points=20_000_000)
