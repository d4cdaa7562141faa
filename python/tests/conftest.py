"""Shared fixtures of the Python tests: the repository, the fdi command and a runner for it.

ctest sets FDI_SOURCE_DIR, FDI_CLI (the fdi executable of the same build) and PYTHONPATH (the
build tree's python/ directory, where the package fdi is assembled); run by hand, the defaults
are the repository this file is in and its build/ directory."""

import json
import os
import subprocess

import pytest

ROOT = os.environ.get("FDI_SOURCE_DIR", os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("FDI_CLI", os.path.join(ROOT, "build", "tools", "fdi", "fdi"))
DESIGNS = os.path.join(ROOT, "designs")


def run_cli(*args, rc=0):
    """Runs `fdi args...`; asserts its exit status; returns (stdout, stderr)."""
    assert os.path.isfile(CLI), f"the fdi command is not built: {CLI}"
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=False)
    assert p.returncode == rc, f"fdi {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p.stdout, p.stderr


def cli_json(*args):
    return json.loads(run_cli(*args, "--json")[0])


@pytest.fixture
def vehicle():
    import fdi
    return fdi.Model.load(os.path.join(DESIGNS, "vehicle", "model.toml"))


def same_as_json(value, expected, where="", skip=()):
    """Asserts that a Python result (plain values, NumPy arrays, fdi.Event, dicts of them) equals
    the command's --json value `expected` exactly (the JSON writer prints the shortest decimal
    that reads back to the same double, so the numbers must be equal bit for bit): null matches
    None or a non-finite float, "inf" matches +inf, [[re, im], ...] matches a complex array."""
    import math

    import numpy as np

    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            value = [[z.real, z.imag] for z in value.ravel()]
        else:
            value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    elif hasattr(value, "kind") and hasattr(value, "time") and hasattr(value, "faults") and not isinstance(value, dict):
        value = {"time": value.time, "kind": value.kind, "faults": list(value.faults)}
    if expected is None:
        assert value is None or (isinstance(value, float) and not math.isfinite(value)), (where, value)
    elif expected == "inf" and isinstance(value, float):
        assert value == math.inf, where
    elif isinstance(expected, dict):
        assert isinstance(value, dict), (where, type(value))
        for k, v in expected.items():
            if k in skip:
                continue
            assert k in value, f"{where}.{k}: missing"
            same_as_json(value[k], v, f"{where}.{k}", skip)
    elif isinstance(expected, list):
        value = list(value)
        assert len(value) == len(expected), (where, len(value), len(expected))
        for i, (a, b) in enumerate(zip(value, expected)):
            same_as_json(a, b, f"{where}[{i}]", skip)
    elif isinstance(expected, bool):
        assert bool(value) == expected and isinstance(value, (bool, int)), (where, value, expected)
    elif isinstance(expected, (int, float)):
        assert isinstance(value, (int, float)) and value == expected, (where, value, expected)
    else:
        assert value == expected, (where, value, expected)


def compare_result(result, cli, skip=()):
    """Every key of the command's --json (but `skip`) against the result's attribute of that name;
    returns the number of keys compared."""
    n = 0
    for k, v in cli.items():
        if k in skip:
            continue
        same_as_json(getattr(result, k), v, k, skip)
        n += 1
    return n
