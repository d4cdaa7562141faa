#!/usr/bin/env bash
# The closed-loop tests 1-3 of Tan & Habib (README.md, "Closed-loop tests 1-3"): for each loop (the
# printed model with the proposed LQR, model_phys.toml with the rig controller) design the
# reconstruction observer, set its thresholds with fdi thresholds' default (the low-pass evaluation
# filter and hold of a reconstruction) from 100 fault-free runs of test 2, and evaluate 20 Monte Carlo
# runs of each test; prints the Markdown table of README.md (raw and filtered reconstruction error,
# detections, false alarms).
# usage: designs/pendulum/closed_loop_tests.sh [FDI] [OUTDIR] [RUNS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fdi=${1:-$here/../../build/tools/fdi/fdi}
out=${2:-$(mktemp -d)}
runs=${3:-20}
mkdir -p "$out"
"$fdi" reconstruct "$here/model.toml" -o "$out/obs.json" > /dev/null
"$fdi" reconstruct "$here/model_phys.toml" --ts 0.005 -o "$out/obs_phys.json" > /dev/null
"$fdi" thresholds "$out/obs.json" "$here/model.toml" --scenario "$here/scenario_closed_loop.toml" --runs 100 --threads 2 \
  -o "$out/thr.json" > /dev/null
"$fdi" thresholds "$out/obs_phys.json" "$here/model_phys.toml" --scenario "$here/scenario_phys_closed_loop.toml" --runs 100 \
  --threads 2 -o "$out/thr_phys.json" > /dev/null
echo "| test | loop | RMS of e raw (mean / max) [rad] | max \|e\| raw | RMS of e filtered (mean / max) | max \|e\| filtered | detected / faults | detection delay mean / max [s] | false alarms (runs with one) |"
echo "|---|---|---|---|---|---|---|---|---|"
for row in "1|faultfree_closed_loop|printed model, LQR|model.toml|thr.json" \
           "2|closed_loop|printed model, LQR|model.toml|thr.json" \
           "3|reference_closed_loop|printed model, LQR|model.toml|thr.json" \
           "1|phys_faultfree_closed_loop|E-phys, rig, 200 Hz|model_phys.toml|thr_phys.json" \
           "2|phys_closed_loop|E-phys, rig, 200 Hz|model_phys.toml|thr_phys.json" \
           "3|phys_reference_closed_loop|E-phys, rig, 200 Hz|model_phys.toml|thr_phys.json"; do
  IFS='|' read -r test scen loop model thr <<< "$row"
  "$fdi" evaluate "$out/$thr" "$here/$model" --scenario "$here/scenario_$scen.toml" --runs "$runs" --threads 2 --json \
    > "$out/eval_$scen.json"
  python3 - "$out/eval_$scen.json" "$test" "$loop" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
(r,) = j["reconstruction"]
f = r["filtered"]
det = f"{j['detected']} / {j['labels']}"
delay = f"{j['mean_delay']:.3g} / {j['max_delay']:.3g}" if j["detected"] else "–"
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['rms_mean']:.3g} / {r['rms_max']:.3g} | {r['max_abs']:.3g} | "
      f"{f['rms_mean']:.3g} / {f['rms_max']:.3g} (gamma {f['gamma']:.3g}) | {f['max_abs']:.3g} | {det} | {delay} | "
      f"{j['false_alarms']} ({j['false_alarm_runs']}) |")
PY
done
