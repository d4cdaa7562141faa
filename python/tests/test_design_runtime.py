"""fdi.design and fdi.Runtime: the decoupling equation of the generators, the file `fdi design`
writes, and the runtime over the vehicle log against `fdi replay --json` (model -> design ->
runtime round trip)."""

import glob
import json
import os

import numpy as np
import pytest

import fdi
from conftest import DESIGNS, cli_json, run_cli

VEHICLE = os.path.join(DESIGNS, "vehicle")


def freq_resp(sys_like, s):
    A, E, B, C, D = sys_like.A, sys_like.E, sys_like.B, sys_like.C, sys_like.D
    if A.shape[0] == 0:
        return D.astype(complex)
    return C @ np.linalg.solve(s * E - A, B) + D


def test_exact_generator_decouples_by_its_defining_equation(vehicle):
    # r = Q [y; u] with Q [Gu Gd Gf,dec; I 0 0] = 0: checked here in NumPy at sampled frequencies
    # from the plant's and the generator's matrices, not from the library's certificate.
    decouple = ["f_ay", "f_axbar", "f_beta"]
    d = fdi.design(vehicle, faults=["f_r"], decouple=decouple)
    (g,) = d.generators
    G = vehicle.state_space()
    assert g.Q.inputs == G.outputs + vehicle.inputs("u")
    cols = G.input_indices("u") + G.input_indices("d") + [G.inputs.index(f) for f in decouple]
    ny, nu = len(G.outputs), len(vehicle.inputs("u"))
    for w in [0.0, 0.1, 1.0, 10.0, 100.0]:
        s = 1j * w
        Gs = freq_resp(G, s)
        reads = np.vstack([Gs, np.hstack([np.eye(nu), np.zeros((nu, Gs.shape[1] - nu))])])
        Qs = freq_resp(g.Q, s)
        leak = Qs @ reads[:, cols]
        assert np.linalg.norm(leak) <= 1e-9 * np.linalg.norm(Qs) * np.linalg.norm(reads[:, cols])
        rf = Qs @ reads[:, G.input_indices("f")]
        assert np.linalg.norm(rf[:, vehicle.faults.index("f_r")]) > 1e-3 * np.linalg.norm(Qs)
    assert g.signature[vehicle.faults.index("f_r")] == 1
    assert all(g.signature[vehicle.faults.index(f)] == 0 for f in decouple)
    assert g.decoupling_residual < 1e-8
    assert np.all(np.real(np.linalg.eigvals(g.Q.A)) < 0)


def strip_volatile(doc):
    doc = dict(doc)
    doc.pop("provenance")
    return doc


def test_design_file_equals_fdi_design(vehicle, tmp_path):
    S = fdi.signatures(vehicle)
    rows = [S[0], S[1], S[8]]
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"faults": S.faults, "signatures": rows}))
    run_cli("design", vehicle.source, "--spec", spec, "--ts", "0.01", "-o", tmp_path / "cli.json")
    d = fdi.design(vehicle, structure=rows, ts=0.01)
    d.write(tmp_path / "py.json")
    cli = json.loads((tmp_path / "cli.json").read_text())
    py = json.loads((tmp_path / "py.json").read_text())
    assert strip_volatile(py) == strip_volatile(cli)
    assert json.loads(d.json())["residual_generators"] == cli["residual_generators"]
    assert [g.signature for g in d.generators] == rows
    assert py["provenance"]["command"].startswith("fdi.design(")


MODELS = sorted(glob.glob(os.path.join(DESIGNS, "*", "model*.toml")) + [os.path.join(DESIGNS, "dc_motor", "parity.toml")])


@pytest.mark.parametrize("path", MODELS, ids=lambda p: os.path.relpath(p, DESIGNS))
def test_design_equals_fdi_design_on_every_model(path, tmp_path):
    # The default (one generator detecting every fault) and --all (one per achievable signature).
    m = fdi.Model.load(path)
    ts = [] if m.ts > 0 else ["--ts", "0.01"]
    for opts, kw in (([], {}), (["--all"], {"structure": fdi.signatures(m)})):
        run_cli("design", path, *opts, *ts, "-o", tmp_path / "cli.json")
        d = fdi.design(m, ts=0.0 if m.ts > 0 else 0.01, **kw)
        d.write(tmp_path / "py.json")
        cli = json.loads((tmp_path / "cli.json").read_text())
        assert strip_volatile(json.loads((tmp_path / "py.json").read_text())) == strip_volatile(cli), opts
        assert len(d.generators) == len(cli["residual_generators"]) >= 1


def test_no_generator_is_a_numerical_error(vehicle):
    S = fdi.signatures(vehicle)
    impossible = next(r for r in ([int(b) for b in f"{k:09b}"] for k in range(1, 512)) if r not in S)
    with pytest.raises(fdi.NumericalError, match="no generator could be designed"):
        fdi.design(vehicle, structure=[impossible])


def read_log(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return names, data


@pytest.fixture(scope="module")
def vehicle_run(tmp_path_factory):
    """The vehicle pipeline of tests/cli: the paper's test case simulated, a bank designed in
    Python, thresholds from 20 fault-free runs, and `fdi replay --json` of it."""
    out = tmp_path_factory.mktemp("vehicle")
    run_cli("simulate", os.path.join(VEHICLE, "model.toml"), "--scenario", os.path.join(VEHICLE, "scenario.toml"),
            "-o", out / "log.csv")
    model = fdi.Model.load(os.path.join(VEHICLE, "model.toml"))
    S = fdi.signatures(model)
    d = fdi.design(model, structure=[S[0], [0, 0, 0, 0, 0, 1, 1, 1, 0], S[1], S[2]], ts=0.01)
    d.write(out / "design.json")
    run_cli("thresholds", out / "design.json", model.source, "--scenario",
            os.path.join(VEHICLE, "scenario_faultfree.toml"), "--runs", "20", "--margin", "1.5", "-o", out / "thr.json")
    replay = cli_json("replay", out / "thr.json", out / "log.csv")
    return out, replay


def events_of(out):
    events = out if isinstance(out, list) else out.events
    return [{"kind": e.kind, "time": e.time, **({"faults": e.faults} if e.kind == "isolated" else {})}
            for e in events]


def test_runtime_replay_equals_fdi_replay(vehicle_run):
    out, cli = vehicle_run
    rt = fdi.Runtime(out / "thr.json")
    r = rt.replay(out / "log.csv")
    assert cli["events"] and cli["events"][0]["kind"] == "detected" and cli["events"][0]["time"] > 2.5
    assert events_of(r) == cli["events"]
    assert (r.samples, r.missing_samples, r.invalid_samples) == (cli["samples"], cli["missing_samples"], cli["invalid_samples"])
    assert r.rows == cli["rows"] and r.faults == cli["faults"] and r.ts == cli["ts"]


def test_runtime_run_on_numpy_samples_equals_fdi_replay(vehicle_run):
    out, cli = vehicle_run
    rt = fdi.Runtime(str(out / "thr.json"))
    names, data = read_log(out / "log.csv")
    assert rt.signals == ["beta_m", "r_m", "ay_m", "axbar_m", "deltaF", "deltaR", "MwL", "MwR"]
    samples = data[:, [names.index(s) for s in rt.signals]]
    r = rt.run(samples, time=data[:, 0])
    assert events_of(r) == cli["events"]
    k, rows = samples.shape[0], len(cli["rows"])
    assert r.value.shape == (k, rows) and r.bit.shape == (k, rows) and r.time.shape == (k,)
    assert r.residual.shape == (k, len(r.residual_names))
    # The bits are the thresholds' test of the evaluated values (no hold time, no latch here).
    np.testing.assert_array_equal(r.bit, (r.value > np.array(r.thresholds)).astype(float))
    # Default times are k * ts: the same events when the log starts at 0 on the design's grid.
    assert events_of(rt.run(samples)) == cli["events"]
    with pytest.raises(ValueError, match="samples: 7 columns for the 8 signals"):
        rt.run(samples[:, :7])


def test_step_by_step_is_the_run(vehicle_run):
    out, cli = vehicle_run
    rt = fdi.Runtime(out / "thr.json")
    names, data = read_log(out / "log.csv")
    samples = data[:, [names.index(s) for s in rt.signals]]
    r = rt.run(samples, time=data[:, 0])
    steps = [rt.step(samples[k], t=data[k, 0]) for k in range(samples.shape[0])]
    assert events_of([e for o in steps for e in o.events]) == cli["events"]
    assert np.array_equal(np.array([o.value for o in steps]), r.value)
    assert np.array_equal(np.array([o.residual for o in steps]), r.residual)
    assert np.array_equal(np.array([o.bit for o in steps]), r.bit)
    rt.reset()
    first = rt.step(samples[0])
    assert first.time == 0.0 and np.array_equal(first.value, r.value[0])
    with pytest.raises(ValueError, match="sample: 3 values for the 8 signals"):
        rt.step(samples[0, :3])


def test_runtime_from_a_design_object_is_the_written_file(vehicle, tmp_path):
    d = fdi.design(vehicle, faults=["f_r"], decouple=["f_ay"], ts=0.01)
    d.write(tmp_path / "d.json")
    x = np.random.default_rng(1).standard_normal((200, 8))
    a, b = fdi.Runtime(d).run(x), fdi.Runtime(tmp_path / "d.json").run(x)
    assert np.array_equal(a.residual, b.residual) and np.abs(a.residual).max() > 0


def largest_gap_inside(call):
    """Runs call() in a thread while this thread stamps times; returns (largest gap between the
    stamps inside the call, the call's duration)."""
    import threading
    import time
    span, stamps, done = [], [], threading.Event()

    def work():
        t0 = time.perf_counter()
        call()
        span.extend([t0, time.perf_counter()])
        done.set()

    th = threading.Thread(target=work)
    th.start()
    k = 0
    while not done.is_set():
        k += 1
        if k % 200 == 0:
            stamps.append(time.perf_counter())
    th.join()
    t0, t1 = span
    inside = [t0] + [t for t in stamps if t0 < t < t1] + [t1]
    return max(b - a for a, b in zip(inside, inside[1:])), t1 - t0


def test_the_gil_is_released_while_the_library_computes(vehicle):
    # While one thread is inside fdi.design (a bank of 67 generators), another Python thread runs.
    # With the GIL held throughout, it stops for the whole call: one gap as long as the call (the
    # same harness around sorted() of 2e6 floats, which holds the GIL: a gap of 0.53 s in 0.55 s).
    # A loaded machine may deschedule this thread for a while: three tries, one must show it.
    S = list(fdi.signatures(vehicle))
    tries = [largest_gap_inside(lambda: fdi.design(vehicle, structure=S)) for _ in range(3)]
    assert all(duration > 0.04 for _, duration in tries), "the call is too short to tell"
    assert any(gap < 0.5 * duration for gap, duration in tries), tries
