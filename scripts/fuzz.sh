#!/usr/bin/env bash
# libFuzzer harnesses of the readers (fuzz/, issue 18) under ASan + UBSan: the sanitizer
# configuration of the readers, the runtime's design loader and the fuzzers that CI builds and runs.
# Built with clang -O1 in build-fuzz/ (only the readers' sources, fuzz/CMakeLists.txt); each harness
# runs over its seed corpus fuzz/corpus/<name>/ (a scratch copy: the repository's corpus is read,
# never written) and then for SECONDS of new inputs, JOBS harnesses at a time.
#   bash scripts/fuzz.sh [SECONDS=10] [HARNESS...]        (FDI_FUZZ_JOBS=N, default nproc)
# FDI_FUZZ_EIGEN_OBJECT=PATH: the main build's eigen_instances.cpp.o, linked instead of compiled
# (fuzz/CMakeLists.txt; scripts/test.sh sets it).
# scripts/test.sh (CI) runs `scripts/fuzz.sh 3`. Exit status 1 on any finding (crash, sanitizer
# report, uncaught exception, timeout > 10 s, > 2 GB); the input is kept in build-fuzz/findings/.
# Prints the executions of each harness. The mutation seed is fixed (FDI_FUZZ_SEED, default 1), so a
# CI run explores the same inputs each time (up to where the time cut falls): a finding is
# reproducible, not a lottery; FDI_FUZZ_SEED=0 asks libFuzzer for a random seed. FDI_FUZZ_RUNS=N
# stops each harness after N inputs (libFuzzer's -runs, the corpus included), SECONDS then being a
# cap only: with the seed fixed the inputs tried are then the same on every machine (CI uses this).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-10}"; shift || true
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "fuzz.sh: SECONDS: '$seconds' is not a whole number >= 1" >&2; exit 2
fi
all=(model expression log scenario estimation structure runtime_design engine_design)
harnesses=("${@:-${all[@]}}")
for h in "${harnesses[@]}"; do
  if [[ ! -f "$root/fuzz/fuzz_$h.cpp" ]]; then
    echo "fuzz.sh: HARNESS: '$h' is not one of: ${all[*]}" >&2; exit 2
  fi
done
jobs="${FDI_FUZZ_JOBS:-$(nproc)}"
build="$root/build-fuzz"
bash "$root/scripts/install_deps.sh"
mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DFDI_FUZZ=ON -DFDI_SANITIZE=ON -DFDI_WERROR=ON -DFDI_BUILD_TESTS=OFF -DFDI_BUILD_BENCHMARKS=OFF -DFDI_PYTHON=OFF \
  -DFDI_MPI=OFF -DFDI_FUZZ_EIGEN_OBJECT="${FDI_FUZZ_EIGEN_OBJECT:-}" > "$build/configure.log"
cmake --build "$build" --parallel "$(nproc)" --target "${harnesses[@]/#/fuzz_}"
mkdir -p "$build/findings"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1

run_one() {  # run_one HARNESS: one fuzzing run, its log in build-fuzz/fuzz_HARNESS.log, status in .rc
  local h="$1" work="$build/corpus/$1" log="$build/fuzz_$1.log" rc=0
  rm -rf "$work"; mkdir -p "$work"
  "$build/fuzz/fuzz_$h" "$work" "$root/fuzz/corpus/$h" -max_total_time="$seconds" -seed="${FDI_FUZZ_SEED:-1}" -runs="${FDI_FUZZ_RUNS:--1}" -max_len=16384 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/findings/$h-" > "$log" 2>&1 || rc=$?
  echo "$rc" > "$build/fuzz_$h.rc"
}

for h in "${harnesses[@]}"; do
  rm -f "$build/fuzz_$h.rc"
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
  run_one "$h" &
done
wait
status=0
for h in "${harnesses[@]}"; do
  log="$build/fuzz_$h.log"
  if [[ "$(cat "$build/fuzz_$h.rc" 2>/dev/null)" == 0 ]]; then
    echo "fuzz_$h: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') executions, no finding"
  else
    echo "fuzz_$h: FINDING (log $log):"; grep -m5 -E "ERROR|runtime error|terminate|SUMMARY" "$log" || tail -5 "$log"
    status=1
  fi
done
exit $status
