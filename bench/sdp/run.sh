#!/bin/bash
# BRL observer family: fdi::solvers::solve_sdp vs CSDP, same SDPA problems, same run.
# usage: bench/sdp/run.sh [BUILD_DIR]     (default BUILD_DIR: build/ at the repository root)
#   SDP_BENCH_N80=1   also n = 80 (CSDP alone takes ~200 s per variant here; ours ~10+ min)
#   SDP_BENCH_DIR=dir keep the generated files there (default: a temporary directory)
# Needs /usr/bin/python3 with numpy/scipy (brl_family.py) and csdp (coinor-csdp).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${SDP_BENCH_DIR:-$(mktemp -d)}
ns=5,10,20,40
[ -n "${SDP_BENCH_N80:-}" ] && ns=$ns,80
tags=$(/usr/bin/python3 "$here/make_brl.py" "$out" "$ns")
exec "$build/bench/sdp/sdp_brl_benchmark" "$out" $tags
