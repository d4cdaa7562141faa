#!/usr/bin/env bash
# libFuzzer harnesses of the readers (fuzz/, issue 18) under ASan + UBSan, built with clang in
# build-fuzz/ (only the harnesses and the layers they link), each run for SECONDS over a scratch
# copy of its seed corpus fuzz/corpus/<name>/ (the repository's corpus is read, never written).
#   bash scripts/fuzz.sh [SECONDS=10] [HARNESS...]
# Exit status 1 on the first finding (crash, sanitizer report, uncaught exception, timeout, out of
# memory); the input is kept in build-fuzz/findings/. Prints the executions of each harness.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-10}"; shift || true
# The default set: the harnesses whose layers compile with clang today. runtime_design,
# engine_design, estimation and scenario link lib/runtime, which clang 14 with libstdc++ 12 does not
# compile yet (lib/runtime/src/json.h: std::pair<std::string, Json> of the incomplete Json in
# Json::members); name them to try.
all=(model expression log structure)
harnesses=("${@:-${all[@]}}")
build="$root/build-fuzz"
bash "$root/scripts/install_deps.sh" --fuzz
mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DFDI_FUZZ=ON -DFDI_SANITIZE=ON -DFDI_WERROR=ON -DFDI_BUILD_TESTS=OFF -DFDI_BUILD_BENCHMARKS=OFF -DFDI_PYTHON=OFF \
  -DFDI_UNITY_BUILD=ON > "$build/configure.log"
cmake --build "$build" --parallel "$(nproc)" --target "${harnesses[@]/#/fuzz_}"
mkdir -p "$build/findings"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1
status=0
for h in "${harnesses[@]}"; do
  work="$build/corpus/$h"
  rm -rf "$work"; mkdir -p "$work"
  log="$build/fuzz_$h.log"
  if "$build/fuzz/fuzz_$h" "$work" "$root/fuzz/corpus/$h" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/findings/$h-" > "$log" 2>&1; then
    echo "fuzz_$h: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') executions in ${seconds} s, no finding"
  else
    echo "fuzz_$h: FINDING (log $log):"; grep -m5 -E "ERROR|runtime error|terminate|SUMMARY" "$log" || tail -5 "$log"
    status=1
  fi
done
exit $status
