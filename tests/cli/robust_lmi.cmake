# fdi design --method robust-lmi (included by tests/cli/CMakeLists.txt; issue 22, CONTRACTS section 15): the
# robust filter of the small plant (x' = -a x + u, a in [0.9, 1.1], two sensors with a fault each) over its box,
# its --json keys, the design file used unchanged by fdi thresholds (Monte Carlo over the box) and fdi replay
# (the step fault on y1 at 4 s is detected), the SDPA file of the LMI, the certified infeasible bound, bad input.
fdi_cli_test(design_robust_lmi_json RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --ts 0.01 -o ${_out}/robust_lmi.json --json
      --sdpa ${_out}/robust_lmi.dat-s
  OUTPUTS ${_out}/robust_lmi.json
  OUT_REGEX "\"beta\": null,.*\"gamma_guaranteed\": [0-9.e-]+,.*\"gamma_sampled_max\": [0-9.e-]+,.*\"name\": \"robust_lmi\",\n *\"order\": 1,.*\"sdp_status\": \"solved\",\n *\"signature\": \\[\n *1,\n *1\n *\\],.*\"vertices\": 2\n.*\"method\": \"robust-lmi\""
  FILE_REGEX ${_out}/robust_lmi.json "\"method\": \"robust-lmi\".*\"vertices\": 2"
  SETUP cli_robust_lmi)
fdi_cli_test(design_robust_lmi_sdpa RC 0 CMD sdp ${_out}/robust_lmi.dat-s --json
  OUT_REGEX "\"status\": \"solved\"" REQUIRES cli_robust_lmi)
fdi_cli_test(design_robust_lmi_thresholds RC 0
  CMD thresholds ${_out}/robust_lmi.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 20 --margin 1.3
      --threads 2 -o ${_out}/robust_lmi_thr.json
  OUTPUTS ${_out}/robust_lmi_thr.json OUT_REGEX "20 fault-free runs, margin 1.3" REQUIRES cli_robust_lmi
  SETUP cli_robust_lmi_thr)
fdi_cli_test(design_robust_lmi_replay RC 0 CMD replay ${_out}/robust_lmi_thr.json ${_out}/log.csv --json
  -o ${_out}/robust_lmi_trace.csv OUTPUTS ${_out}/robust_lmi_trace.csv
  OUT_REGEX "\"kind\": \"detected\",\n *\"time\": 4\\.[0-9]*" REQUIRES "cli_log;cli_robust_lmi_thr")
fdi_cli_test(design_robust_lmi_infeasible RC 1
  CMD design ${_data}/plant.toml --method robust-lmi --gamma-max 0.01 -o ${_out}/x_robust1.json --json
  OUTPUTS ${_out}/x_robust1.json OUT_REGEX "\"gamma_guaranteed\": null,.*\"sdp_status\": \"infeasible\""
  ERR_REGEX "robust-lmi: no filter \\(sdp_status infeasible\\)" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_transfer RC 2
  CMD design ${_data}/transfer/zuniga_henrion.toml --method robust-lmi -o ${_out}/x_robust2.json
  OUTPUTS ${_out}/x_robust2.json ERR_REGEX "zuniga_henrion.toml: transfer: robust-lmi: needs a state-space model" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_other_options RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --faults f1 -o ${_out}/x_robust3.json
  OUTPUTS ${_out}/x_robust3.json ERR_REGEX "--method robust-lmi: --faults.* do not apply" ERR_LINES 1)
fdi_cli_test(design_gamma_max_alone RC 2 CMD design ${_data}/plant.toml --gamma-max 1 -o ${_out}/x_robust4.json
  OUTPUTS ${_out}/x_robust4.json ERR_REGEX "--gamma-max/--sdpa: only with --method robust-lmi" ERR_LINES 1)
