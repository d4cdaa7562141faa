#!/usr/bin/env python3
"""Hostile outputs (issue 18 item 2): one case per run,
  hostile_outputs.py FDI DATA DESIGNS WORK CASE
FDI the fdi binary, DATA tests/cli/data, DESIGNS designs/, WORK the case's scratch directory
(emptied first). Every case asserts: the command ends by exit (no signal) within the time limit, with
the status stated; a refused run prints one line on stderr naming the output file and writes
nothing; every input (content, inode, kind) and every special file is untouched; no temporary
(.NAME.fdi-tmp.*) or backup (.fdi-bak.*) file is left in WORK."""
import hashlib
import os
import shutil
import stat
import subprocess
import sys

FDI, DATA, DESIGNS, WORK, CASE = sys.argv[1:6]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
fail = []


def snapshot(paths):
    """Kind, inode and content hash of each path (lstat: a symlink is itself)."""
    out = {}
    for p in paths:
        st = os.lstat(p)
        digest = None
        if stat.S_ISREG(st.st_mode):
            digest = hashlib.sha256(open(p, "rb").read()).hexdigest()
        elif stat.S_ISLNK(st.st_mode):
            digest = os.readlink(p)
        out[p] = (stat.S_IFMT(st.st_mode), st.st_ino, st.st_rdev, digest)
    return out


def run(args, rc, untouched=(), absent=(), err_names=None, timeout=30):
    before = snapshot(untouched)
    for p in absent:
        assert not os.path.lexists(p), p
    try:
        r = subprocess.run([FDI] + args, cwd=WORK, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        fail.append(f"{args}: no exit within {timeout} s")
        return None
    show = f"fdi {' '.join(args)}\nstatus {r.returncode}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}"
    if r.returncode < 0:
        fail.append(f"killed by signal {-r.returncode}\n{show}")
    elif r.returncode != rc:
        fail.append(f"exit status {r.returncode}, expected {rc}\n{show}")
    if rc == 2:
        lines = r.stderr.splitlines()
        if len(lines) != 1:
            fail.append(f"stderr has {len(lines)} lines, expected 1\n{show}")
        if err_names and err_names not in r.stderr:
            fail.append(f"stderr does not name {err_names}\n{show}")
    after = snapshot(untouched)
    for p in untouched:
        if before[p] != after[p]:
            fail.append(f"{p} changed: {before[p]} -> {after[p]}\n{show}")
    if rc != 0:
        for p in absent:
            if os.path.lexists(p):
                fail.append(f"a refused run left {p} behind\n{show}")
    return r


def leftovers():
    found = []
    for root, _dirs, files in os.walk(WORK):
        found += [os.path.join(root, f) for f in files if ".fdi-tmp." in f or ".fdi-bak." in f]
    return found


def w(name):
    return os.path.join(WORK, name)


def setup_plant():
    for f in ("plant.toml", "scenario.toml", "design.json"):
        shutil.copy(os.path.join(DATA, f), w(f))


def wheel_log():
    wd = os.path.join(DESIGNS, "wheel_drive")
    r = subprocess.run([FDI, "simulate", f"{wd}/model.toml", "--scenario", f"{wd}/scenario.toml", "-o", w("wd.csv")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return f"{wd}/model.toml"


SIM = ["simulate", "plant.toml", "--scenario", "scenario.toml"]
INPUTS = [w("plant.toml"), w("scenario.toml"), w("design.json")]


def case_export_c_over_its_design():
    setup_plant()
    run(["export-c", "design.json", "-o", "design.json"], 2, INPUTS, err_names="design.json: is an input of this command")


def case_thresholds_in_place():
    setup_plant()
    run(["thresholds", "design.json", "plant.toml", "--scenario", "scenario.toml", "--runs", "2", "-o", "design.json"], 2,
        INPUTS, err_names="design.json: is an input")


def case_input_by_other_names():
    setup_plant()
    os.mkdir(w("sub"))
    os.link(w("plant.toml"), w("hard.csv"))
    os.symlink("scenario.toml", w("soft.csv"))
    for out in ("sub/../plant.toml", "./scenario.toml", "hard.csv", "soft.csv", w("plant.toml")):
        run(SIM + ["-o", out], 2, INPUTS + [w("hard.csv"), w("soft.csv")], err_names=f"{out}: is an input of this command")


def case_device_node():
    setup_plant()
    run(SIM + ["-o", "/dev/null"], 2, INPUTS + ["/dev/null"], err_names="/dev/null: is not a regular file")
    if not stat.S_ISCHR(os.lstat("/dev/null").st_mode):
        fail.append("/dev/null is no longer a character device")


def case_fifo():
    setup_plant()
    os.mkfifo(w("pipe"))
    run(SIM + ["-o", "pipe"], 2, INPUTS + [w("pipe")], err_names="pipe: is not a regular file", timeout=10)


def case_directory():
    setup_plant()
    os.mkdir(w("out"))
    run(SIM + ["-o", "out"], 2, INPUTS + [w("out")], err_names="out: is a directory")


def case_symlink_written_through():
    setup_plant()
    os.mkdir(w("real"))
    open(w("real/log.csv"), "w").write("old\n")
    os.symlink("real/log.csv", w("link.csv"))
    os.symlink("real/new.csv", w("dangling.csv"))
    for out, target in (("link.csv", "real/log.csv"), ("dangling.csv", "real/new.csv")):
        run(SIM + ["-o", out], 0, INPUTS)
        if not os.path.islink(w(out)):
            fail.append(f"{out} is no longer a symbolic link")
        if not open(w(target)).read().startswith("time,y1,y2,u\n"):
            fail.append(f"{target} (the target of {out}) does not hold the log")


def case_stdout_dash():
    setup_plant()
    r = run(SIM + ["-o", "-"], 0, INPUTS)
    # standard output holds the log alone; the summary line goes to standard error
    if r is not None and not r.stdout.startswith("time,y1,y2,u\n0,"):
        fail.append(f"standard output is not the log alone:\n{r.stdout[:300]}")
    if r is not None and "wrote -" not in r.stderr:
        fail.append(f"the summary is not on standard error:\n{r.stderr[:300]}")
    if os.path.lexists(w("-")):
        fail.append("a file named - was written")
    run(["design", "plant.toml", "-o", "-", "--json"], 2, INPUTS, err_names="--json and an output to - both write to standard output")


def case_estimate_two_outputs_one_bad():
    spec = os.path.join(DESIGNS, "dc_motor", "estimation.toml")
    open(w("log.csv"), "w").write("time,U\n0,0\n")
    run(["estimate", spec, "log.csv", "-o", "a.csv", "--export", "no_dir/x.json"], 2, [w("log.csv"), spec],
        absent=[w("a.csv")], err_names="no_dir/x.json: the directory does not exist")


def case_arr_plot_export_one_bad():
    model = wheel_log()
    run(["arr", model, "wd.csv", "--plot", "p.svg", "--export", "no_dir/x.json"], 2, [w("wd.csv"), model],
        absent=[w("p.svg")], err_names="no_dir/x.json: the directory does not exist")
    run(["arr", model, "wd.csv", "--plot", "p.svg", "--export", "p.svg"], 2, [w("wd.csv"), model],
        absent=[w("p.svg")], err_names="p.svg: is written twice by this command")
    run(["arr", model, "wd.csv", "--plot", "p.svg", "-o", "wd.csv"], 2, [w("wd.csv"), model],
        absent=[w("p.svg")], err_names="wd.csv: is an input of this command")
    # all three valid: all three written
    run(["arr", model, "wd.csv", "--plot", "p.svg", "--export", "x.json", "-o", "a.csv"], 0, [w("wd.csv"), model])
    for f in ("p.svg", "x.json", "a.csv"):
        if not os.path.isfile(w(f)):
            fail.append(f"{f} not written")


CASES = {k[5:]: v for k, v in globals().items() if k.startswith("case_")}
if CASE not in CASES:
    sys.exit(f"unknown case {CASE}; cases: {', '.join(CASES)}")
CASES[CASE]()
left = leftovers()
if left:
    fail.append(f"temporary files left behind: {left}")
if fail:
    print("\n\n".join(fail))
    sys.exit(1)
print(f"{CASE}: ok")
