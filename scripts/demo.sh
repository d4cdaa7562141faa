#!/usr/bin/env bash
# README command (1): install the dependencies, build the fdi command, and run the main job on
# the built-in examples (designs/): analyze the five plants of the source papers, then the design-and-replay
# pipeline on the vehicle (Ho & Ossmann, vehicle dynamics FDI, 2014) and on the inverted pendulum (Tan & Habib, c. 2004).
# Everything it writes goes to out/demo/ (DEMO_OUT overrides).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
out="${DEMO_OUT:-$root/out/demo}"
bash "$root/scripts/build.sh" "$build" -DFDI_UNITY_BUILD=ON -DFDI_PRECOMPILED_HEADERS=ON -- fdi
fdi="$build/tools/fdi/fdi"
mkdir -p "$out"
step() { printf '\n==== %s\n$ fdi %s\n' "$1" "${*:2}"; "$fdi" "${@:2}"; }

for m in vehicle dc_motor winding pendulum wheel_drive; do
  step "analyze: $m" analyze "$root/designs/$m/model.toml"
done

v="$root/designs/vehicle"
step "vehicle: every fault signature achievable by exact decoupling (the paper: 67)" \
  signatures "$v/model.toml"
# The whole pipeline in one command, every option derived from the model and the scenario (no
# recipe; fdi/evaluation/pipeline_defaults.h): select (faults normalised by the outputs' peaks in a
# nominal run, residual poles at -5/T for the shortest fault episode T, ranking by the noise-aware
# detection margin for the scenario) -> thresholds (200 fault-free runs, P(false alarm) 0.001) ->
# simulate -> replay -> evaluate (20 faulty and 100 fault-free runs on other seeds) -> plot, and a
# report. It prints each step's command line; designs/vehicle/SELECTION.md is the hand-made recipe
# these rules reproduce.
step "vehicle: the pipeline select -> thresholds -> simulate -> replay -> evaluate -> plot, options derived from the model and the scenario" \
  pipeline "$v/model.toml" --scenario "$v/scenario.toml" --threads "$(nproc)" --force -o "$out/vehicle"

p="$root/designs/pendulum"
step "pendulum: BRL sensor-fault reconstruction observer (Tan & Habib), SDP by barrier on Ipopt" \
  reconstruct "$p/model.toml" --ts 0.01 -o "$out/pendulum_design.json"
step "pendulum: thresholds from 20 fault-free runs" \
  thresholds "$out/pendulum_design.json" "$p/model.toml" --scenario "$p/scenario.toml" \
  --runs 20 --margin 1.5 --hold 1 -o "$out/pendulum_thr.json"
step "pendulum: simulate the incipient angle-sensor fault" \
  simulate "$p/model.toml" --scenario "$p/scenario.toml" -o "$out/pendulum_log.csv"
step "pendulum: replay" \
  replay "$out/pendulum_thr.json" "$out/pendulum_log.csv" -o "$out/pendulum_trace.csv"
step "pendulum: plot" plot "$out/pendulum_trace.csv" --scenario "$p/scenario.toml" -o "$out/pendulum.svg"

printf '\ndemo: outputs in %s\n' "$out"
