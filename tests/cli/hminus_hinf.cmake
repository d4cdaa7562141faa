# fdi design --method robust-lmi --band w1,w2 (included by tests/cli/CMakeLists.txt; issue 22 item 3, CONTRACTS
# section 15): the H-/H-inf observer of the small plant (x' = -a x + u, a in [0.9, 1.1], two sensors with a fault
# each) over its box, its --json keys, the SDPA file of the first SDP re-solved by fdi sdp, the design file used
# unchanged by fdi thresholds (Monte Carlo over the box) and fdi replay, an unstable box (no filter), bad input.
fdi_cli_test(design_hminus_hinf_json RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --band 0,1 --ts 0.01 -o ${_out}/hminus_hinf.json --json
      --sdpa ${_out}/hminus_hinf.dat-s
  OUTPUTS ${_out}/hminus_hinf.json
  OUT_REGEX "\"band\": \\[\n *0\\.0,\n *1\\.0\n *\\],\n *\"beta\": [0-9][0-9.e-]*,.*\"gamma_guaranteed\": 1\\.0,.*\"gamma_sampled_max\": [0-9.e-]+,.*\"iterations\": [1-9][0-9]*,\n *\"name\": \"hminus_hinf\",\n *\"order\": 1,\n *\"sample_points\": 203,\n *\"sdp_status\": \"solved(_inaccurate)?\",\n *\"signature\": \\[\n *1,\n *1\n *\\],.*\"vertices\": 2\n.*\"method\": \"robust-lmi\""
  FILE_REGEX ${_out}/hminus_hinf.json "\"hminus_hinf\": {\n *\"band\": \\[0\\.0, 1\\.0\\],\n *\"beta\": [0-9].*\"method\": \"robust-lmi\""
  SETUP cli_hminus_hinf)
fdi_cli_test(design_hminus_hinf_sdpa RC 0 CMD sdp ${_out}/hminus_hinf.dat-s --json
  OUT_REGEX "\"status\": \"solved\"" REQUIRES cli_hminus_hinf)
fdi_cli_test(design_hminus_hinf_thresholds RC 0
  CMD thresholds ${_out}/hminus_hinf.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 20 --margin 1.3
      --threads 2 -o ${_out}/hminus_hinf_thr.json
  OUTPUTS ${_out}/hminus_hinf_thr.json OUT_REGEX "20 fault-free runs, margin 1.3" REQUIRES cli_hminus_hinf
  SETUP cli_hminus_hinf_thr)
fdi_cli_test(design_hminus_hinf_replay RC 0 CMD replay ${_out}/hminus_hinf_thr.json ${_out}/log.csv --json
  -o ${_out}/hminus_hinf_trace.csv OUTPUTS ${_out}/hminus_hinf_trace.csv
  OUT_REGEX "\"kind\": \"detected\"" REQUIRES "cli_log;cli_hminus_hinf_thr")
fdi_cli_test(design_hminus_hinf_unstable RC 1
  CMD design ${_data}/hminus_hinf/unstable.toml --method robust-lmi --band 0,1 -o ${_out}/x_hminus1.json --json
  OUTPUTS ${_out}/x_hminus1.json OUT_REGEX "\"beta\": null,.*\"gamma_guaranteed\": null,.*\"sdp_status\": \"infeasible\""
  ERR_REGEX "robust-lmi --band: no filter \\(infeasible\\): no common Lyapunov matrix of the plant over the 2 vertices" ERR_LINES 1)
# --sdpa is written only with the design: exit 1 writes neither the design nor the SDPA file.
fdi_cli_test(design_hminus_hinf_sdpa_on_failure RC 1
  CMD design ${_data}/hminus_hinf/unstable.toml --method robust-lmi --band 0,1 -o ${_out}/x_hminus9.json
      --sdpa ${_out}/x_hminus9.dat-s
  OUTPUTS ${_out}/x_hminus9.json ${_out}/x_hminus9.dat-s ERR_REGEX "robust-lmi --band: no filter \\(infeasible\\)" ERR_LINES 1)
# ... nor when the export fails after the solve (Tustin prewarped above the Nyquist frequency of --ts).
fdi_cli_test(design_hminus_hinf_sdpa_export_failure RC 2
  CMD design ${_data}/plant.toml --method robust-lmi,tustin --band 0,1 --ts 0.01 --prewarp 1000 -o ${_out}/x_hminus9e.json
      --sdpa ${_out}/x_hminus9e.dat-s
  OUTPUTS ${_out}/x_hminus9e.json ${_out}/x_hminus9e.dat-s ERR_REGEX "prewarp frequency must be below the Nyquist" ERR_LINES 1)
# --max-work: the cap of the first SDP's work overridden (refused before any solve, naming the coordinates).
fdi_cli_test(design_hminus_hinf_max_work RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band 0,1 --max-work 100 -o ${_out}/x_hminus10.json
  OUTPUTS ${_out}/x_hminus10.json
  ERR_REGEX "plant.toml: parameters: robust-lmi --band: 2 vertices of the box coordinates \\(a\\) give an SDP of work [0-9.e+]+ .*above the limit 100" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_discrete RC 2
  CMD design ${_data}/hminus_hinf/discrete.toml --method robust-lmi --band 0,1 -o ${_out}/x_hminus2.json
  OUTPUTS ${_out}/x_hminus2.json ERR_REGEX "discrete.toml: domain: --band: the H-/H-inf design" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_order RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band 2,1 -o ${_out}/x_hminus3.json
  OUTPUTS ${_out}/x_hminus3.json ERR_REGEX "--band: need finite 0 <= w1 < w2 \\[rad/s\\], got '2,1'" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_negative RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band -1,2 -o ${_out}/x_hminus4.json
  OUTPUTS ${_out}/x_hminus4.json ERR_REGEX "--band: need finite 0 <= w1 < w2" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_nan RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band nan,2 -o ${_out}/x_hminus5.json
  OUTPUTS ${_out}/x_hminus5.json ERR_REGEX "--band: " ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_reference RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band 0,1 --reference exact -o ${_out}/x_hminus7.json
  OUTPUTS ${_out}/x_hminus7.json ERR_REGEX "^fdi: --reference: not with --band[^\n]*\n$" ERR_LINES 1)
# The work cap of robust-lmi (kMaxRobustLmiWork = 1e9) on the scheme's first SDP: the 4096 vertices of the
# six-state plant are refused before any solve (review: it used to run 68 s and 216 MB, then exit 1).
fdi_cli_test(design_hminus_hinf_band_work_cap RC 2
  CMD design ${_data}/robust_lmi/many_parameters.toml --method robust-lmi --band 0,1 -o ${_out}/x_hminus8.json
  OUTPUTS ${_out}/x_hminus8.json
  ERR_REGEX "many_parameters.toml: parameters: robust-lmi --band: 4096 vertices of the box coordinates \\(p1, p2, .*p12\\) give an SDP of work [0-9.]+e\\+[0-9]+ .*above the limit 1e\\+09" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_one RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band 1 -o ${_out}/x_hminus6.json
  OUTPUTS ${_out}/x_hminus6.json ERR_REGEX "--band: expected w1,w2" ERR_LINES 1)
fdi_cli_test(design_hminus_hinf_band_alone RC 2 CMD design ${_data}/plant.toml --band 0,1 -o ${_out}/x_hminus7.json
  OUTPUTS ${_out}/x_hminus7.json ERR_REGEX "--band: only with --method robust-lmi" ERR_LINES 1)
