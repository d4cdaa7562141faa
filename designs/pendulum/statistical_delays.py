#!/usr/bin/env python3
"""The delay table of STATISTICAL.md (issue 19) for the pendulum in closed loop (printed model, proposed LQR):
chi-square, CUSUM and GLR tests on the whitened Kalman innovation at one false-alarm level, and the current
evaluation (the reconstruction observer of `fdi reconstruct` with fdi thresholds' default low-pass evaluation
filter and hold), on the same runs. The table's functions are those of designs/vehicle/statistical_delays.py.
Standard library only; runs the fdi binary given.

Usage: python3 designs/pendulum/statistical_delays.py FDI OUTDIR [--P 1e-4] [--no-observer] [--sizes S1,S2,..]
                                                        [--verbose]
Prints the markdown tables (and the commands it ran, with --verbose): the tests at the one-sigma step, then per
step size (written to OUTDIR as copies of scenario_statistical_closed_loop.toml) CUSUM, GLR and the observer."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "vehicle"))
import statistical_delays as table  # noqa: E402  (the vehicle's script: parser, kalman_rows, ...)

MODEL = os.path.join(HERE, "model.toml")
FAULTY = os.path.join(HERE, "scenario_statistical_closed_loop.toml")
FREE = os.path.join(HERE, "scenario_faultfree_statistical_closed_loop.toml")
FREE_RANDOM = os.path.join(HERE, "scenario_faultfree_random_statistical_closed_loop.toml")
FAULTS = ["f_theta"]
SWEEP_TESTS = ["cusum:1", "cusum:0.5", "glr:50"]
SIGNATURE_TESTS = ["glr:50:step:f_theta"]  # the GLR of f_theta's signature through the innovation


def sized_scenario(outdir, size):
    """FAULTY with the step's size replaced (the one line `size  = 0.001 ...` of its [[faults]])."""
    lines = open(FAULTY).read().splitlines(True)
    (i,) = [k for k, line in enumerate(lines) if line.startswith("size ")]
    lines[i] = f"size  = {size!r}\n"
    path = os.path.join(outdir, f"scenario_step_{size!r}.toml")
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def sweep(fdi, outdir, designs, sizes, verbose):
    """Per step size the detections, mean / max delay and the alarm onsets outside the fault window (false alarms)
    of 20 runs, for each (label, design) of `designs`."""
    cols = " | ".join(f"{label}: detected, mean / max delay [s], false alarms" for label, _ in designs)
    print("\n| step size [rad] | " + cols + " |\n|" + "---|" * (1 + len(designs)))
    for size in sizes:
        scen = sized_scenario(outdir, size)
        cells = []
        for _, d in designs:
            ev = table.evaluate(fdi, d, scen, 20, verbose, MODEL)
            delay = f"{ev['mean_delay']:.3f} / {ev['max_delay']:.2f}" if ev["detected"] else "- / -"
            cells.append(f"{ev['detected']}/{ev['labels']}, {delay}, {ev['false_alarms']}")
        print(f"| {size:g} | " + " | ".join(cells) + " |")


def main():
    ap = table.parser()
    ap.add_argument("--no-observer", action="store_true", help="leave out the current evaluation (observer)")
    ap.add_argument("--sizes", default="0.001,0.002,0.005,0.01,0.03",
                    help="step sizes [rad] of the second table (empty: none)")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    fdi, v = os.path.abspath(a.fdi), a.verbose
    rows = table.kalman_rows(fdi, a.outdir, MODEL, FAULTY, FREE, FREE_RANDOM, FAULTS, table.TESTS + SIGNATURE_TESTS, a.P, v)
    if not a.no_observer:
        d = os.path.join(a.outdir, "obs.json")
        t = os.path.join(a.outdir, "obs_thresholds.json")
        table.run([fdi, "reconstruct", MODEL, "-o", d], v)
        table.run([fdi, "thresholds", d, MODEL, "--scenario", FAULTY, "--runs", "100", "--threads", "2", "-o", t], v)
        label = "reconstruction observer, default low-pass filter and hold | Monte Carlo | -"
        rows.append(table.scored_row(lambda ev: label, fdi, t, MODEL, FAULTY, FREE, FREE_RANDOM, FAULTS, v))
    print(f"P = {a.P:g} per sample and row (ts = 0.01 s: theory {a.P / 0.01:g} alarms/s for the one row)\n")
    print(table.header(FAULTS))
    for r in rows:
        print(r)
    sizes = [float(x) for x in a.sizes.split(",") if x]
    if sizes:
        designs = [(f"`{t}`", os.path.join(a.outdir, "kalman_" + t.replace(":", "_") + ".json")) for t in SWEEP_TESTS]
        if not a.no_observer:
            designs.append(("observer", t))
        sweep(fdi, a.outdir, designs, sizes, v)
    return 0


if __name__ == "__main__":
    sys.exit(main())
