#!/usr/bin/env python3
"""Runs `fdi signatures MODEL --json` on every model and checks that the fdichkspec information
(signatures, rdims, orders, least_orders) equals the published reference and is the same for every
form of the plant.  Usage: compare_signatures.py FDI REFERENCE.json NAME MODEL...  Exit 0 when
all agree, 1 naming the first difference."""
import json
import subprocess
import sys

KEYS = ("signatures", "rdims", "orders", "least_orders")


def main() -> int:
    fdi, ref_path, name, models = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    with open(ref_path, encoding="utf-8") as f:
        ref = json.load(f)[name]
    for model in models:
        out = subprocess.run([fdi, "signatures", model, "--json"], capture_output=True, text=True, check=False)
        if out.returncode != 0:
            print(f"{model}: fdi signatures exited {out.returncode}: {out.stderr.strip()}")
            return 1
        got = json.loads(out.stdout)
        for key in KEYS:
            if got.get(key) != ref[key]:
                print(f"{model}: {key} = {got.get(key)}, the reference ({name}) has {ref[key]}")
                return 1
        if len(got["degrees"]) != len(got["signatures"]) or any(
            sum(d) != o for d, o in zip(got["degrees"], got["orders"])
        ):
            print(f"{model}: degrees {got['degrees']} do not sum to orders {got['orders']}")
            return 1
        print(f"{model}: {', '.join(f'{k} {got[k]}' for k in KEYS)}: as the reference")
    return 0


if __name__ == "__main__":
    sys.exit(main())
