#!/usr/bin/env python3
"""docs/fdi-design-1.schema.json is a valid JSON Schema, accepts the test designs and rejects
broken variants. Exit 77 (skipped) when the jsonschema module is not installed."""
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
    broken = {
        "format": lambda x: x.__setitem__("format", "fdi-design/2"),
        "continuous": lambda x: x["residual_generators"][0].__setitem__("domain", "continuous"),
        "signature bit": lambda x: x["residual_generators"][0]["signature"].__setitem__(0, 2),
        "negative threshold": lambda x: x["residual_generators"][0].__setitem__("threshold", -1),
        "missing A": lambda x: x["residual_generators"][0].pop("A"),
        "evaluation": lambda x: x["residual_generators"][0].__setitem__("evaluation", {"kind": "rms"}),
    }
    for what, edit in broken.items():
        b = copy.deepcopy(d)
        edit(b)
        if validator.is_valid(b):
            print(f"{path}: accepted with a broken {what}")
            failures += 1
print("ok" if failures == 0 else f"{failures} failures")
sys.exit(1 if failures else 0)
