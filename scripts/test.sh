#!/usr/bin/env bash
# README command (2): install the dependencies, build everything with warnings as errors, run the
# whole test suite (unit, reference, CLI, install), then the sanitizer stage: the libFuzzer
# harnesses of the readers and the runtime's loader, clang -O1 under ASan + UBSan, over their seed
# corpus and then new inputs up to FDI_FUZZ_RUNS (default 8000) inputs each, with a fixed seed, so
# the same inputs on every machine (FDI_FUZZ_SECONDS, default 30, only caps a harness's time;
# scripts/fuzz.sh, build-fuzz/; a crash or a sanitizer report fails). .ci/run runs exactly this.
#   bash scripts/test.sh              Release build in build/ (the benchmarks are not built: CI's
#                                     12-minute budget; they compile in ~85 s of CPU)
#   bash scripts/test.sh --bench      the same, with the benchmarks (bench/) built too
#   bash scripts/test.sh --sanitize   ASan + UBSan build in build-sanitize/ (slower)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench=OFF
if [[ "${1:-}" == "--bench" ]]; then bench=ON; shift; fi
if [[ "${1:-}" == "--sanitize" ]]; then
  build="$root/build-sanitize"
  bash "$root/scripts/build.sh" "$build" -DFDI_WERROR=ON -DFDI_SANITIZE=ON -DFDI_BUILD_BENCHMARKS=OFF -DFDI_UNITY_BUILD=ON -DFDI_PRECOMPILED_HEADERS=ON
else
  build="$root/build"
  bash "$root/scripts/build.sh" "$build" -DFDI_WERROR=ON -DFDI_BUILD_BENCHMARKS=$bench -DFDI_UNITY_BUILD=ON -DFDI_PRECOMPILED_HEADERS=ON
fi
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 900
# The Eigen instances compiled once, above (not from the GCC ASan build: another sanitizer runtime).
eigen_object="$build/lib/CMakeFiles/fdi_core.dir/src/core/eigen_instances.cpp.o"
[[ "$build" == "$root/build" && -f "$eigen_object" ]] || eigen_object=""
FDI_FUZZ_EIGEN_OBJECT="$eigen_object" FDI_FUZZ_RUNS="${FDI_FUZZ_RUNS:-8000}" \
  bash "$root/scripts/fuzz.sh" "${FDI_FUZZ_SECONDS:-30}"
