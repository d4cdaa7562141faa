#!/usr/bin/env python3
"""docs/fdi-design-1.schema.json is a valid JSON Schema, accepts the test designs (residual
generators, observers, "arr" sections) and rejects broken variants of each part a design has. Exit 77 (skipped) when the jsonschema module is not installed."""
import copy
import json
import sys

try:
    import jsonschema
except ImportError:
    print("jsonschema not installed: skipped")
    sys.exit(77)

schema_path, *designs = sys.argv[1:]
schema = json.load(open(schema_path))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)

failures = 0
for path in designs:
    d = json.load(open(path))
    errors = list(validator.iter_errors(d))
    for e in errors:
        print(f"{path}: {list(e.path)}: {e.message}")
    failures += len(errors)
    broken = {}
    if d.get("residual_generators"):
        broken.update({
            "format": lambda x: x.__setitem__("format", "fdi-design/2"),
            "continuous": lambda x: x["residual_generators"][0].__setitem__("domain", "continuous"),
            "signature bit": lambda x: x["residual_generators"][0]["signature"].__setitem__(0, 2),
            "negative threshold": lambda x: x["residual_generators"][0].__setitem__("threshold", -1),
            "missing A": lambda x: x["residual_generators"][0].pop("A"),
            "evaluation": lambda x: x["residual_generators"][0].__setitem__("evaluation", {"kind": "rms"}),
        })
    if "arr" in d:
        arr = lambda x: x["arr"]
        rel = lambda x: x["arr"]["relations"][0]
        # the first relation with the vertex rule ("bound" absent or "vertex"), if there is one
        vertex = [r for r in d["arr"]["relations"] if r.get("bound", "vertex") == "vertex"]
        vr = lambda x: next(r for r in x["arr"]["relations"] if r.get("bound", "vertex") == "vertex")
        continuous = d["arr"].get("domain", "continuous") == "continuous"
        broken.update({
            "arr format": lambda x: x.__setitem__("format", "fdi-design/2"),
            "arr order 0": lambda x: arr(x).__setitem__("order", 0),
            "arr order 11": lambda x: arr(x).__setitem__("order", 11),
            "arr domain": lambda x: arr(x).__setitem__("domain", "hybrid"),
            "arr without relations": lambda x: arr(x).__setitem__("relations", []),
            "arr missing vertices": lambda x: arr(x).pop("vertices"),
            "arr negative skip_samples": lambda x: arr(x).__setitem__("skip_samples", -1),
            "arr negative rounding": lambda x: arr(x).__setitem__("rounding", -1e-12),
            "arr parametric flag": lambda x: arr(x).__setitem__("parametric", [2] * len(arr(x)["faults"])),
            "arr repeated signal": lambda x: arr(x)["signals"].append(arr(x)["signals"][0]),
            "arr relation signature bit": lambda x: rel(x)["signature"].__setitem__(0, 2),
            "arr relation negative fault_gain": lambda x: rel(x)["fault_gain"].__setitem__(0, -1),
            "arr relation negative measurement_bound": lambda x: rel(x).__setitem__("measurement_bound", -1),
            "arr relation text nominal": lambda x: rel(x)["nominal"].__setitem__(0, "1"),
            "arr relation certified": lambda x: rel(x).__setitem__("certified", 1),
        })
        if vertex:
            broken["arr relation missing delta"] = lambda x: vr(x).pop("delta")
            broken["arr unavailable with vertex rows"] = lambda x: vr(x).__setitem__("bound", "unavailable")
            broken["arr vertex with sub-box rows"] = lambda x: vr(x).__setitem__("delta_lower", vr(x)["delta"])
        interval = [r for r in d["arr"]["relations"] if r.get("bound") == "interval"]
        if interval:
            ir = lambda x: next(r for r in x["arr"]["relations"] if r.get("bound") == "interval")
            broken.update({
                "arr interval without delta_upper": lambda x: ir(x).pop("delta_upper"),
                "arr interval with vertex rows": lambda x: ir(x).__setitem__("delta", ir(x)["delta_lower"]),
                "arr bound": lambda x: ir(x).__setitem__("bound", "box"),
            })
        if continuous:
            broken.update({
                "arr continuous without svf": lambda x: arr(x).__setitem__("svf", None),
                "arr svf without Phi": lambda x: arr(x)["svf"].pop("Phi"),
            })
        else:
            broken["arr discrete with a filter"] = lambda x: arr(x).__setitem__("svf", {
                "order": 2, "Phi": [[1, 0], [0, 1]], "G1": [0, 0], "G2": [0, 0], "top": [0, 0], "gain": 0})
    for what, edit in broken.items():
        b = copy.deepcopy(d)
        edit(b)
        if validator.is_valid(b):
            print(f"{path}: accepted with a broken {what}")
            failures += 1
print("ok" if failures == 0 else f"{failures} failures")
sys.exit(1 if failures else 0)
