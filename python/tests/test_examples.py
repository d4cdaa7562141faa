"""The scripts of examples/python run headless (each checks its own claims with asserts and exits
non-zero otherwise) and write their figure: an SVG that parses, with the title and one curve per
plotted column."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from conftest import ROOT

EXAMPLES = os.path.join(ROOT, "examples", "python")
SVG = "{http://www.w3.org/2000/svg}"


@pytest.mark.parametrize("script, svg, title, panels", [
    ("vehicle_pipeline.py", "vehicle_pipeline.svg", "vehicle: |r_i| and thresholds", 9),
    ("pendulum_reconstruction.py", "pendulum_reconstruction.svg", "pendulum: reconstruction", 3),
    ("winding_estimation.py", "winding_estimation.svg", "winding: indicators", 11),
])
def test_example_runs_and_writes_its_figure(script, svg, title, panels, tmp_path):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), str(tmp_path)], capture_output=True, text=True,
                       check=False, timeout=60)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "wrote" in p.stdout
    root = ET.parse(tmp_path / svg).getroot()
    texts = [t.text or "" for t in root.iter(SVG + "text")]
    assert any(t.startswith(title) for t in texts), texts[:3]
    curves = [e for e in root.iter(SVG + "polyline")] + [e for e in root.iter(SVG + "path")]
    assert len(curves) >= panels
    assert any(t.strip() in ("t [s]", "time [s]") or "[s]" in t for t in texts)  # the time axis is labelled
