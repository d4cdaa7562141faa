#!/bin/bash
# BRL observer family: fdi::solvers::solve_sdp vs CSDP, SDPA and DSDP, same SDPA problems, same run.
# usage: bench/sdp/run.sh [BUILD_DIR]     (default BUILD_DIR: build/ at the repository root)
#   SDP_BENCH_N80=1   also n = 80 (m = 4521; CSDP ~20 min per variant on this machine, ours a few minutes)
#   SDP_BENCH_N160=1  also n = 160 (m = 18001: ~2.6 GB per dense m x m matrix, ~16 GB in all for ours;
#                     ~2e12 flops per factorisation; CSDP's memory and time are of the same order)
#   SDP_PEERS=sdpa,dsdp  the peers besides CSDP (default both; empty: CSDP only)
#   SDP_REDUCED=1     also the projection-lemma form (Y eliminated; line sdp_reduced, README.md)
#   SDP_FULL=0        with SDP_REDUCED=1: the reduced form only; SDP_CSDP_REF=tag=cpu:eta,...: CSDP's stored figures
#   SDP_BENCH_DIR=dir keep the generated files there (default: a temporary directory)
# Needs /usr/bin/python3 with numpy (brl_family.py), csdp (coinor-csdp); sdpa and dsdp5
# (packages sdpa, dsdp; scripts/install_deps.sh --peers) are skipped with a message if missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${SDP_BENCH_DIR:-$(mktemp -d)}
ns=5,10,20,40
[ -n "${SDP_BENCH_N80:-}" ] && ns=$ns,80
[ -n "${SDP_BENCH_N160:-}" ] && ns=$ns,160
tags=$(/usr/bin/python3 "$here/make_brl.py" "$out" "$ns")
exec "$build/bench/sdp/sdp_brl_benchmark" "$out" $tags
