"""Bad input raises fdi.InputError with the file and key the CLI prints; numerical outcomes and
misuse raise fdi.NumericalError and ValueError."""

import json
import os

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, run_cli

GOOD = """format = "fdi-model/1"
states = ["x"]
outputs = ["y"]
[inputs]
u = ["u"]
{faults}
[matrices]
A = [[-1]]
Bu = [[1]]
C = [[1]]
"""


def cli_error(*args):
    """The one line the CLI prints on bad input (exit 2), without its "fdi: " prefix."""
    _, err = run_cli(*args, rc=2)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fdi: ")
    return lines[0][len("fdi: "):]


def test_model_error_carries_file_and_key_as_the_cli_prints_them(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD.format(faults='f = ["f1"]').replace("A = [[-1]]", "A = [[-1, 2]]"))
    with pytest.raises(fdi.InputError) as e:
        fdi.Model.load(bad)
    assert e.value.file == str(bad)
    assert e.value.key.startswith("matrices.A")
    assert e.value.problem
    assert str(e.value) == cli_error("signatures", bad)


def test_unknown_key_names_the_key(tmp_path):
    bad = tmp_path / "typo.toml"
    bad.write_text("paramters = 1\n" + GOOD.format(faults='f = ["f1"]'))
    with pytest.raises(fdi.InputError) as e:
        fdi.Model.load(str(bad))
    assert (e.value.file, e.value.key) == (str(bad), "paramters")
    assert "did you mean 'parameters'" in e.value.problem
    assert str(e.value) == cli_error("signatures", bad)


def test_missing_file_and_a_model_without_faults(tmp_path):
    with pytest.raises(fdi.InputError) as e:
        fdi.Model.load(tmp_path / "none.toml")
    assert e.value.file == str(tmp_path / "none.toml") and e.value.key == ""
    nofault = tmp_path / "nofault.toml"
    nofault.write_text(GOOD.format(faults=""))
    m = fdi.Model.load(nofault)
    with pytest.raises(fdi.InputError) as e:
        fdi.signatures(m)
    assert (e.value.file, e.value.key) == (str(nofault), "inputs.f")
    with pytest.raises(fdi.InputError):
        fdi.design(m)


def test_design_file_error_carries_the_runtime_key(tmp_path, vehicle):
    fdi.design(vehicle, faults=["f_r"], ts=0.01).write(tmp_path / "d.json")
    doc = json.loads((tmp_path / "d.json").read_text())
    doc["residual_generators"][0]["D"][0] = doc["residual_generators"][0]["D"][0] + [1.0]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(fdi.InputError) as e:
        fdi.Runtime(bad)
    assert e.value.file == str(bad)
    assert e.value.key.startswith("residual_generators[0].D")
    log = tmp_path / "log.csv"
    np.savetxt(log, np.zeros((5, 9)), delimiter=",", header="time,a,b,c,d,e,f,g,h", comments="")
    assert str(e.value) == cli_error("replay", bad, log)


def test_log_error_and_misuse(tmp_path, vehicle):
    d = fdi.design(vehicle, faults=["f_r"], ts=0.01)
    rt = fdi.Runtime(d)
    log = tmp_path / "short.csv"
    log.write_text("time,beta_m\n0,1\n0.01,2\n")
    with pytest.raises(fdi.InputError) as e:
        rt.replay(log)
    assert e.value.file == str(log)
    with pytest.raises(ValueError, match="faults: unknown fault 'f_nope'"):
        fdi.design(vehicle, faults=["f_nope"])
    with pytest.raises(ValueError, match="poles: .* is not stable"):
        fdi.design(vehicle, faults=["f_r"], poles=[1.0])
    with pytest.raises(ValueError, match="method"):
        fdi.design(vehicle, method="parity")
    assert issubclass(fdi.InputError, fdi.Error) and issubclass(fdi.NumericalError, fdi.Error)


def test_errors_of_every_seed_model_are_none():
    # Every model in designs/ loads (the negative tests above must not pass for a loader that always fails).
    for name in ("vehicle", "pendulum", "wheel_drive", "winding", "dc_motor"):
        assert fdi.Model.load(os.path.join(DESIGNS, name, "model.toml")).faults
