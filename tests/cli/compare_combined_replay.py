#!/usr/bin/env python3
"""fdi replay of a design with residual generators and an "arr" section equals the two replays of
its parts alone (tests/cli/combined_replay.cmake):
  compare_combined_replay.py BOTH.json BOTH.csv GEN.json GEN.csv ARR.json ARR.csv
(the --json outputs and -o traces of the three replays). Checks: the merged events, filtered by
"source" and without it, are each part's events in order; the events are in time order; every other
key of the generators' output is unchanged; "arr" holds the ARR replay's rows, faults, ts, counts; the
CSV is the generators' columns then the ARR ones prefixed "arr.", every cell the same text. Both
parts must have events (else the comparison would be empty)."""
import csv
import json
import sys

both_j, both_csv, gen_j, gen_csv, arr_j, arr_csv = sys.argv[1:]
both, gen, arr = (json.load(open(p)) for p in (both_j, gen_j, arr_j))
fail = []

for source, part in (("residual_generators", gen), ("arr", arr)):
    mine = [{k: v for k, v in e.items() if k != "source"} for e in both["events"] if e.get("source") == source]
    if mine != part["events"]:
        fail.append(f"events of {source}: {mine} != {part['events']}")
    if not part["events"]:
        fail.append(f"{source}: no event in the replay of the part alone (the test compares nothing)")
if any("source" not in e for e in both["events"]):
    fail.append("an event without source")
times = [e["time"] for e in both["events"]]
if times != sorted(times):
    fail.append(f"events not in time order: {times}")
for k, v in gen.items():
    if k != "events" and both.get(k) != v:
        fail.append(f"key {k}: {both.get(k)} != {v} (the generators' replay)")
if both.get("kind") != "residual_generators+arr":
    fail.append(f"kind: {both.get('kind')}")
for k in ("rows", "faults", "ts", "missing_samples", "invalid_samples"):
    if both["arr"].get(k) != arr[k]:
        fail.append(f"arr.{k}: {both['arr'].get(k)} != {arr[k]}")

rows = lambda p: list(csv.reader(open(p)))
b, g, a = rows(both_csv), rows(gen_csv), rows(arr_csv)
expect_header = g[0] + ["arr." + n for n in a[0][1:]]
if b[0] != expect_header:
    fail.append(f"CSV header {b[0]} != {expect_header}")
if not (len(b) == len(g) == len(a)):
    fail.append(f"CSV rows {len(b)}, {len(g)}, {len(a)}")
else:
    for i in range(1, len(b)):
        if b[i] != g[i] + a[i][1:] or g[i][0] != a[i][0]:
            fail.append(f"CSV line {i + 1} differs")
            break

for f in fail:
    print(f)
print("ok: %d + %d events, %d samples" % (len(gen["events"]), len(arr["events"]), len(b) - 1) if not fail else
      f"{len(fail)} failures")
sys.exit(1 if fail else 0)
