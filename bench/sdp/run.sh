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
#   SDP_BLAS=reference|openblas-serial|openblas-pthread  the BLAS and LAPACK of ALL solvers of the run (ours,
#                     csdp, dsdp5; sdpa links its own statically), by LD_LIBRARY_PATH; the system default
#                     (update-alternatives) is not touched. Default reference. OpenBLAS: Debian packages
#                     libopenblas0-serial / libopenblas0-pthread (scripts/install_deps.sh --peers).
#   SDP_BLAS_THREADS=k  OPENBLAS_NUM_THREADS for every solver (default 1; only openblas-pthread uses it)
# Needs /usr/bin/python3 with numpy (brl_family.py), csdp (coinor-csdp); sdpa and dsdp5
# (packages sdpa, dsdp; scripts/install_deps.sh --peers) are skipped with a message if missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
ns=5,10,20,40
[ -n "${SDP_BENCH_N80:-}" ] && ns=$ns,80
[ -n "${SDP_BENCH_N160:-}" ] && ns=$ns,160
export SDP_BLAS=${SDP_BLAS:-reference}
lib=/usr/lib/x86_64-linux-gnu
case $SDP_BLAS in
  reference) blas_dirs=$lib/blas:$lib/lapack ;;
  openblas-serial|openblas-pthread) blas_dirs=$lib/$SDP_BLAS ;;
  *) echo "run.sh: SDP_BLAS=$SDP_BLAS: not one of reference, openblas-serial, openblas-pthread" >&2; exit 2 ;;
esac
for d in ${blas_dirs//:/ }; do
  [ -e "$d/libblas.so.3" ] || [ -e "$d/liblapack.so.3" ] ||
    { echo "run.sh: SDP_BLAS=$SDP_BLAS: $d holds no libblas.so.3 (Debian package libopenblas0-${SDP_BLAS#openblas-}, scripts/install_deps.sh --peers)" >&2; exit 2; }
done
export LD_LIBRARY_PATH=$blas_dirs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export OPENBLAS_NUM_THREADS=${SDP_BLAS_THREADS:-1}
echo "run.sh: SDP_BLAS=$SDP_BLAS LD_LIBRARY_PATH=$LD_LIBRARY_PATH OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS" >&2
out=${SDP_BENCH_DIR:-$(mktemp -d)}
tags=$(/usr/bin/python3 "$here/make_brl.py" "$out" "$ns")
exec "$build/bench/sdp/sdp_brl_benchmark" "$out" $tags
