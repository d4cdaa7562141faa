#!/usr/bin/python3
"""dgemm GFLOP/s of one BLAS library, chosen by path (bench/sdp/README.md, section "BLAS").

usage: dgemm_rate.py LIBBLAS_SO N[,N...] [REPEATS]
  LIBBLAS_SO  e.g. /usr/lib/x86_64-linux-gnu/{blas,openblas-serial,openblas-pthread}/libblas.so.3
  Threads of OpenBLAS-pthread: set OPENBLAS_NUM_THREADS before the call (read when the library loads).
Prints per N:  dgemm lib=<path> n=<n> threads=<env> wall_gflops=<2n^3/best wall> cpu_gflops=<2n^3/best cpu>
and checks C = A B against numpy (max relative error) so a wrong library cannot report a rate.
"""
import ctypes
import os
import sys
import time

import numpy as np


def main():
    if len(sys.argv) < 3:
        sys.stderr.write("usage: dgemm_rate.py LIBBLAS_SO N[,N...] [REPEATS]\n")
        return 2
    path = sys.argv[1]
    if not os.path.isfile(path):
        sys.stderr.write(f"dgemm_rate.py: {path}: no such library\n")
        return 2
    lib = ctypes.CDLL(path)  # its own dgemm_, whatever libblas.so.3 numpy mapped
    dgemm = lib.dgemm_
    ns = [int(s) for s in sys.argv[2].split(",")]
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "unset")
    rng = np.random.default_rng(1)
    c_int, c_dbl, ptr = ctypes.c_int, ctypes.c_double, ctypes.POINTER(ctypes.c_double)
    for n in ns:
        a = np.asfortranarray(rng.standard_normal((n, n)))
        b = np.asfortranarray(rng.standard_normal((n, n)))
        c = np.zeros((n, n), order="F")
        ta = ctypes.c_char(b"N")
        nn, one, zero = c_int(n), c_dbl(1.0), c_dbl(0.0)
        best_w, best_c = float("inf"), float("inf")
        for _ in range(repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            dgemm(ctypes.byref(ta), ctypes.byref(ta), ctypes.byref(nn), ctypes.byref(nn), ctypes.byref(nn),
                  ctypes.byref(one), a.ctypes.data_as(ptr), ctypes.byref(nn), b.ctypes.data_as(ptr),
                  ctypes.byref(nn), ctypes.byref(zero), c.ctypes.data_as(ptr), ctypes.byref(nn))
            best_w = min(best_w, time.perf_counter() - w0)
            best_c = min(best_c, time.process_time() - c0)
        ref = a @ b
        err = np.abs(c - ref).max() / np.abs(ref).max()
        if not err < 1e-12:
            sys.stderr.write(f"dgemm_rate.py: {path}: n={n}: C differs from A B by {err:.2e}\n")
            return 1
        flops = 2.0 * n ** 3
        print(f"dgemm lib={path} n={n} threads={threads} wall_gflops={flops / best_w / 1e9:.2f} "
              f"cpu_gflops={flops / best_c / 1e9:.2f} rel_err={err:.1e}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
