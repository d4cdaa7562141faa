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
