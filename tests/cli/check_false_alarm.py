#!/usr/bin/env python3
"""Measured false-alarm rate of a replayed fault-free log (issue 19): the fraction of samples whose
decision bit `bit_NAME` is set in an `fdi replay -o TRACE.csv` trace, after `skip` samples, must
lie in the 99 % binomial interval of the per-sample probability P the thresholds were set for
(exact: the 0.5 % and 99.5 % quantiles of Binomial(n, P)). Valid when the samples are independent
(a whitened residual with a chi-square window of 1; about so for a CUSUM, restarted after each alarm).
With --at-most (a bound, e.g. the GLR's Bonferroni threshold): only the upper end is checked.
Standard library only.
Usage: check_false_alarm.py TRACE.csv NAME P [skip] [--at-most]. Exits 1 outside the interval.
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
    at_most = "--at-most" in sys.argv
    args = [a for a in sys.argv if a != "--at-most"]
    path, name, P = args[1], args[2], float(args[3])
    skip = int(args[4]) if len(args) > 4 else 0
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))[skip:]
    bits = [int(r["bit_" + name]) for r in rows]
    n, alarms = len(bits), sum(bits)
    lo, hi = binomial_quantile(n, P, 0.005), binomial_quantile(n, P, 0.995)
    print(f"{name}: {alarms} false alarms in {n} samples (rate {alarms / n:.3g}), theory P = {P:g}: "
          f"99 % binomial interval [{lo}, {hi}]" + (" (checked: at most the upper end)" if at_most else ""))
    return 0 if (at_most or lo <= alarms) and alarms <= hi else 1


if __name__ == "__main__":
    sys.exit(main())
