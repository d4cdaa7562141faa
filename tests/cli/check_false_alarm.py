#!/usr/bin/env python3
"""Measured false-alarm rate of a replayed fault-free log (issue 19): the fraction of samples whose
decision bit `bit_NAME` is set in an `fdi replay -o TRACE.csv` trace, after `skip` samples, must
lie in the 99 % binomial interval of the per-sample probability P the thresholds were set for
(exact: the 0.5 % and 99.5 % quantiles of Binomial(n, P)). Valid when the samples are independent
(a whitened residual with a chi-square window of 1). Standard library only.
Usage: check_false_alarm.py TRACE.csv NAME P [skip]. Exits 1 outside the interval.
"""
import csv
import math
import sys


def binomial_quantile(n, p, q):
    """The smallest k with P(X <= k) >= q, X ~ Binomial(n, p) (log-space terms)."""
    acc = 0.0
    for k in range(n + 1):
        logt = math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) + k * math.log(p) + (n - k) * math.log1p(-p)
        acc += math.exp(logt)
        if acc >= q:
            return k
    return n


def main():
    path, name, P = sys.argv[1], sys.argv[2], float(sys.argv[3])
    skip = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))[skip:]
    bits = [int(r["bit_" + name]) for r in rows]
    n, alarms = len(bits), sum(bits)
    lo, hi = binomial_quantile(n, P, 0.005), binomial_quantile(n, P, 0.995)
    print(f"{name}: {alarms} false alarms in {n} samples (rate {alarms / n:.3g}), theory P = {P:g}: "
          f"99 % binomial interval [{lo}, {hi}]")
    return 0 if lo <= alarms <= hi else 1


if __name__ == "__main__":
    sys.exit(main())
