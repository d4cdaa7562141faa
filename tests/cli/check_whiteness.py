#!/usr/bin/env python3
"""Whiteness of a replayed residual (issue 19): the columns NAME[k] (or NAME.k) of an
`fdi replay -o TRACE.csv` trace, after `skip` samples, must have identity sample covariance and no
cross-correlation at lags 1..5, each statistic within its 99 % bound family-wise (Bonferroni over
all of them): var ~ N(1, 2/N), cov and lagged products ~ N(0, 1/N) for N(0, I) white samples.
Standard library only. Usage: check_whiteness.py TRACE.csv NAME [skip]. Exits 1 on a violation.
"""
import csv
import math
import re
import statistics
import sys


def main():
    path, name = sys.argv[1], sys.argv[2]
    skip = int(sys.argv[3]) if len(sys.argv) > 3 else 500
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    pat = re.compile(re.escape(name) + r"(\[\d+\]|\.\d+)?$")
    cols = [i for i, h in enumerate(header) if pat.match(h)]
    if not cols:
        print(f"{path}: no columns {name}[k] in {header}")
        return 1
    data = [[float(r[i]) for i in cols] for r in rows[1 + skip:]]
    n, p, lags = len(data), len(cols), 5
    stats = p * (p + 1) // 2 + lags * p * p
    z = statistics.NormalDist().inv_cdf(1 - 0.01 / (2 * stats))
    worst, bad = 0.0, []
    for i in range(p):
        for j in range(i + 1):
            c = sum(r[i] * r[j] for r in data) / n
            sd = math.sqrt((2.0 if i == j else 1.0) / n)
            dev = abs(c - (1.0 if i == j else 0.0)) / sd
            worst = max(worst, dev)
            if dev > z:
                bad.append(f"covariance ({i},{j}) = {c:.5f} ({dev:.2f} sd)")
    for lag in range(1, lags + 1):
        for i in range(p):
            for j in range(p):
                c = sum(data[t][i] * data[t - lag][j] for t in range(lag, n)) / n
                dev = abs(c) * math.sqrt(n)
                worst = max(worst, dev)
                if dev > z:
                    bad.append(f"lag {lag} ({i},{j}) = {c:.5f} ({dev:.2f} sd)")
    print(f"{name}: {p} components, {n} samples, {stats} statistics, worst {worst:.2f} sd, bound {z:.2f} sd")
    for b in bad:
        print("  outside:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
