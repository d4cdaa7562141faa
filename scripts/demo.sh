#!/usr/bin/env bash
# README command (1): install the dependencies, build the fdi command, and run the main job on
# the built-in examples (designs/): analyze the five seed plants, then the design-and-replay
# pipeline on the vehicle (seed 001) and on the inverted pendulum (seed 004).
# Everything it writes goes to out/demo/ (DEMO_OUT overrides).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
out="${DEMO_OUT:-$root/out/demo}"
bash "$root/scripts/build.sh" "$build" -- fdi
fdi="$build/tools/fdi/fdi"
mkdir -p "$out"
step() { printf '\n==== %s\n$ fdi %s\n' "$1" "${*:2}"; "$fdi" "${@:2}"; }

for m in vehicle dc_motor winding pendulum wheel_drive; do
  step "analyze: $m" analyze "$root/designs/$m/model.toml"
done

v="$root/designs/vehicle"
step "vehicle: every fault signature achievable by exact decoupling (the paper: 67)" \
  signatures "$v/model.toml"
step "vehicle: rank the 67 candidates by robustness to m, cF, cR (+-10 %), select a set" \
  select "$v/model.toml" --threads "$(nproc)" -o "$out/vehicle_design.json"
step "vehicle: evaluation filter (seed 001 eq. 6), nearest-signature decision, thresholds from 100 fault-free Monte Carlo runs" \
  thresholds "$out/vehicle_design.json" "$v/model.toml" --scenario "$v/scenario_faultfree.toml" \
  --runs 100 --evaluation filter:0.5,1,1 --decision hamming --hold 0.2 -o "$out/vehicle_thr.json"
step "vehicle: simulate the paper's two faults (yaw-rate sensor, traction motor)" \
  simulate "$v/model.toml" --scenario "$v/scenario.toml" -o "$out/vehicle_log.csv"
step "vehicle: replay the log through the runtime evaluator" \
  replay "$out/vehicle_thr.json" "$out/vehicle_log.csv" -o "$out/vehicle_trace.csv"
step "vehicle: plot" plot "$out/vehicle_trace.csv" --scenario "$v/scenario.toml" -o "$out/vehicle.svg"

p="$root/designs/pendulum"
step "pendulum: BRL sensor-fault reconstruction observer (seed 004), SDP by barrier on Ipopt" \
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
