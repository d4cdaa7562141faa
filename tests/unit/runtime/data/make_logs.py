#!/usr/bin/env python3
"""Writes the logs of the C example test (CONTRACTS.md section 4) for three_sensors.json.

Plant: y1 = u + f3 + f1, y2 = 2 (u + f3) + f2, u = sin(t), ts = 0.01 s, t in [0, 3].
Fault f1 = 0.5 on [1.0, 1.5); y2 missing (nan, empty cell) at t = 0.50 and 0.51.
"""
import math

def write(path, drop_y2=False, truncate=False):
    rows = []
    for k in range(301):
        t = k * 0.01
        u = math.sin(t)
        f1 = 0.5 if 1.0 - 1e-9 <= t < 1.5 - 1e-9 else 0.0
        y1 = u + f1
        y2 = 2 * u
        y2s = "nan" if k == 50 else ("" if k == 51 else repr(y2))
        rows.append((repr(round(t, 10)), repr(y1), y2s, repr(u)))
    with open(path, "w") as f:
        f.write("time,u,y1\n" if drop_y2 else "time,y1,y2,u\n")
        for i, (t, y1, y2, u) in enumerate(rows):
            if truncate and i == 200:
                f.write(t + "," + y1 + "\n")
                break
            f.write(",".join((t, u, y1) if drop_y2 else (t, y1, y2, u)) + "\n")

write("three_sensors_log.csv")
write("three_sensors_no_y2.csv", drop_y2=True)
write("three_sensors_truncated.csv", truncate=True)
