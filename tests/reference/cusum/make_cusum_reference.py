#!/usr/bin/env python3
"""One-sided CUSUM average run lengths by Page's integral equation, solved with NumPy/SciPy
(independent of the project's C++): for g = max(0, g + s), s ~ N(m, 1), alarm when g > h,
    L(x) = 1 + L(0) Phi(-x - m) + int_0^h L(y) phi(y - x - m) dy,
Nystrom on numpy's Gauss-Legendre nodes (200 of them), then scipy.linalg.solve. m = mu - nu/2.
Also a Monte Carlo estimate (numpy, 20000 runs) of a few rows as a second check.
Writes cusum_reference.txt: nu h mu arl_integral [arl_monte_carlo sem]."""
import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy.linalg import solve
from scipy.stats import norm


def arl(nu, h, mu, n=200):
    m = mu - nu / 2
    t, w = leggauss(n)
    x = 0.5 * h * (t + 1)
    w = 0.5 * h * w
    pts = np.concatenate(([0.0], x))
    K = np.eye(n + 1)
    K[:, 0] -= norm.cdf(-pts - m)
    K[:, 1:] -= w[None, :] * norm.pdf(x[None, :] - pts[:, None] - m)
    return solve(K, np.ones(n + 1))[0]


def monte_carlo(nu, h, mu, runs, rng):
    total = []
    for _ in range(runs):
        g, k = 0.0, 0
        while True:
            k += 1
            g = max(0.0, g + rng.standard_normal() + mu - nu / 2)
            if g > h:
                break
        total.append(k)
    total = np.array(total, float)
    return total.mean(), total.std(ddof=1) / np.sqrt(runs)


rows = []
for nu in (0.5, 1.0, 2.0, 3.0):
    for h in (0.5, 2.0, 4.0, 5.0, 8.0):
        for mu in (0.0, nu):
            rows.append((nu, h, mu, arl(nu, h, mu)))
rng = np.random.default_rng(19)
with open(__file__.replace("make_cusum_reference.py", "cusum_reference.txt"), "w") as f:
    f.write("# nu h mu arl_integral (make_cusum_reference.py: NumPy %s, SciPy leggauss/solve, 200 nodes)\n" % np.__version__)
    for nu, h, mu, a in rows:
        f.write("%.17g %.17g %.17g %.17g\n" % (nu, h, mu, a))
    f.write("# monte_carlo: nu h mu mean sem (numpy default_rng(19), 4000 runs each)\n")
    for nu, h, mu in ((1.0, 2.0, 0.0), (2.0, 2.0, 0.0), (1.0, 4.0, 1.0)):
        mean, sem = monte_carlo(nu, h, mu, 4000, rng)
        f.write("mc %.17g %.17g %.17g %.17g %.17g\n" % (nu, h, mu, mean, sem))
