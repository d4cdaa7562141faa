# CUSUM and GLR thresholds from theory and fdi evaluate's statistical keys (included by
# tests/cli/CMakeLists.txt after kalman_design.cmake, whose Kalman design and fault-free log it uses;
# issue 19, CONTRACTS section 11). --evaluation cusum:NU: h by Page's integral equation for an ARL of
# 1 / P samples (regenerated: 6.4400139 for Siegmund's 6.4391958, rule page_integral); the
# fault-free log replayed through the runtime alarms at a rate in the 99 % binomial interval of P
# (CUSUM alarms are renewals, about Bernoulli(P) per sample), the design of 10 P does not. glr:W: the
# Bonferroni bound, at most P (check_false_alarm.py --at-most), a threshold below it (chi2 at P alone)
# exceeds it. Bad input exits 2 with one line and writes nothing.
fdi_cli_test(thresholds_cusum_theory RC 0
  CMD thresholds ${_out}/kalman.json --evaluation cusum:1 --false-alarm 1e-3 -o ${_out}/kalman_cusum.json --json
  OUTPUTS ${_out}/kalman_cusum.json
  OUT_REGEX "\"arl\": 1000.0.*\"evaluation\": \"cusum\",.*\"nu\": 1.0,.*\"theory\": \\{\n *\"false_alarm_rate\": 0.001,\n *\"mtbfa\": 10.0,\n *\"rule\": \"page_integral\""
  FILE_REGEX ${_out}/kalman_cusum.json "\"evaluation\": {\"kind\": \"cusum\", \"nu\": 1.0},\n *\"threshold\": 6.4400139[0-9]*"
  REQUIRES cli_kalman_design SETUP cli_kalman_cusum)
fdi_cli_test(thresholds_cusum_mtbfa RC 0
  CMD thresholds ${_out}/kalman.json --evaluation cusum:1 --mtbfa 1 -o ${_out}/kalman_cusum_mtbfa.json
  OUTPUTS ${_out}/kalman_cusum_mtbfa.json OUT_REGEX "CUSUM thresholds from theory: false-alarm probability 0.01 per sample \\(mtbfa 1 s\\)"
  REQUIRES cli_kalman_design SETUP cli_kalman_cusum_mtbfa)
fdi_cli_test(thresholds_glr_theory RC 0
  CMD thresholds ${_out}/kalman.json --evaluation glr:20 --false-alarm 1e-3 -o ${_out}/kalman_glr.json --json
  OUTPUTS ${_out}/kalman_glr.json
  OUT_REGEX "\"evaluation\": \"glr\",.*\"theory\": \\{\n *\"false_alarm_rate\": 0.001,\n *\"mtbfa\": 10.0,\n *\"rule\": \"bonferroni_bound\".*\"thresholds\": \\[\n *19.80697510507[0-9]*\n *\\],\n *\"window\": 20"
  FILE_REGEX ${_out}/kalman_glr.json "\"evaluation\": {\"kind\": \"glr\", \"window\": 20},\n *\"threshold\": 19.806975"
  REQUIRES cli_kalman_design SETUP cli_kalman_glr)
# The planted threshold: the chi-square quantile of P = 1e-3 alone (13.8155, P = 2e-2 over W = 20) in a glr:20 design.
fdi_cli_test(thresholds_glr_planted RC 0
  CMD thresholds ${_out}/kalman.json --evaluation glr:20 --false-alarm 2e-2 -o ${_out}/kalman_glr_planted.json
  OUTPUTS ${_out}/kalman_glr_planted.json OUT_REGEX "kalman +13.815[0-9]* +2\n"
  REQUIRES cli_kalman_design SETUP cli_kalman_glr_planted)
foreach(_t cusum cusum_mtbfa glr glr_planted)
  fdi_cli_test(replay_${_t} RC 0 CMD replay ${_out}/kalman_${_t}.json ${_out}/kalman_log.csv -o ${_out}/kalman_${_t}_trace.csv
    OUTPUTS ${_out}/kalman_${_t}_trace.csv REQUIRES "cli_kalman_${_t};cli_kalman_log" SETUP cli_kalman_${_t}_trace)
endforeach()
fdi_cli_test(export_c_cusum RC 0 CMD export-c ${_out}/kalman_cusum.json -o ${_out}/kalman_cusum.c --symbol kalman_design
  OUTPUTS ${_out}/kalman_cusum.c FILE_REGEX ${_out}/kalman_cusum.c "{FDI_EVAL_CUSUM, 1.0, [^}]*}" REQUIRES cli_kalman_cusum)
fdi_cli_test(export_c_glr RC 0 CMD export-c ${_out}/kalman_glr.json -o ${_out}/kalman_glr.c --symbol kalman_design
  OUTPUTS ${_out}/kalman_glr.c FILE_REGEX ${_out}/kalman_glr.c "{FDI_EVAL_GLR, [^}]*, 20, NULL, 0, FDI_PROFILE_STEP}" REQUIRES cli_kalman_glr)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_cusum_false_alarm_rate
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_cusum_trace.csv kalman 1e-3 500)
  set_tests_properties(cli_cusum_false_alarm_rate PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_cusum_trace)
  add_test(NAME cli_cusum_false_alarm_rate_other_p
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_cusum_mtbfa_trace.csv
            kalman 1e-3 500)
  set_tests_properties(cli_cusum_false_alarm_rate_other_p PROPERTIES LABELS cli WILL_FAIL TRUE
                       FIXTURES_REQUIRED cli_kalman_cusum_mtbfa_trace)
  add_test(NAME cli_glr_false_alarm_rate_at_most
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_glr_trace.csv kalman 1e-3 500
            --at-most)
  set_tests_properties(cli_glr_false_alarm_rate_at_most PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_glr_trace)
  add_test(NAME cli_glr_false_alarm_rate_planted
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_glr_planted_trace.csv kalman
            1e-3 500 --at-most)
  set_tests_properties(cli_glr_false_alarm_rate_planted PROPERTIES LABELS cli WILL_FAIL TRUE
                       FIXTURES_REQUIRED cli_kalman_glr_planted_trace)
  add_test(NAME cli_cusum_glr_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/kalman_cusum.json ${_out}/kalman_glr.json)
  set_tests_properties(cli_cusum_glr_design_schema PROPERTIES LABELS cli FIXTURES_REQUIRED "cli_kalman_cusum;cli_kalman_glr")
endif()
# fdi evaluate --json: the keys of CONTRACTS 11; theory from the thresholds' record (per second for the
# one row: P / ts = 0.1, mtbfa 10 s); after Monte Carlo thresholds on the same design, theory is null.
fdi_cli_test(evaluate_cusum_json RC 0
  CMD evaluate ${_out}/kalman_cusum.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 2 --json
  OUT_REGEX "\"detection_delay\": \\{\n *\"ci99\": \\[\n *[0-9.e-]+,\n *[0-9.e-]+\n *\\],\n *\"detected\": 2,\n *\"max\": [0-9.e-]+,\n *\"mean\": [0-9.e-]+\n *\\},.*\"false_alarm_rate\": [0-9.e-]+,\n *\"false_alarm_rate_ci99\": .\n.*\"mtbfa\": [0-9.en-]+,.*\"runs\": 2,\n *\"theory\": \\{\n *\"false_alarm_rate\": 0.1,\n *\"mtbfa\": 10.0,\n *\"per_sample\": 0.001,\n *\"rows\": 1,\n *\"rule\": \"page_integral\""
  REQUIRES cli_kalman_cusum)
fdi_cli_test(thresholds_cusum_monte_carlo RC 0
  CMD thresholds ${_out}/kalman_cusum.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 2 -o ${_out}/kalman_cusum_mc.json
  OUTPUTS ${_out}/kalman_cusum_mc.json REQUIRES cli_kalman_cusum SETUP cli_kalman_cusum_mc)
fdi_cli_test(evaluate_cusum_monte_carlo_no_theory RC 0
  CMD evaluate ${_out}/kalman_cusum_mc.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 1 --json
  OUT_REGEX "\"theory\": \\{\n *\"false_alarm_rate\": null,\n *\"mtbfa\": null,\n *\"rule\": null\n *\\}"
  REQUIRES cli_kalman_cusum_mc)
fdi_cli_test(thresholds_cusum_bad_nu RC 2
  CMD thresholds ${_out}/kalman.json --evaluation cusum:0 --false-alarm 1e-3 -o ${_out}/x_cus1.json
  OUTPUTS ${_out}/x_cus1.json ERR_REGEX "--evaluation cusum:NU: NU must be a mean change > 0" ERR_LINES 1 REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_cusum_unreachable_rate RC 2
  CMD thresholds ${_out}/kalman.json --evaluation cusum:4 --false-alarm 0.5 -o ${_out}/x_cus2.json
  OUTPUTS ${_out}/x_cus2.json ERR_REGEX "--evaluation cusum: cusum_threshold: a mean time between false alarms of 2.0* samples is below" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_bad_window RC 2
  CMD thresholds ${_out}/kalman.json --evaluation glr:0 --false-alarm 1e-3 -o ${_out}/x_glr1.json
  OUTPUTS ${_out}/x_glr1.json ERR_REGEX "--evaluation glr:W: W must be a whole number of samples >= 1" ERR_LINES 1 REQUIRES cli_kalman_design)
# beyond the runtime's window limit (10^6 samples): refused here, not written for every reader to refuse
fdi_cli_test(thresholds_glr_window_over_limit RC 2
  CMD thresholds ${_out}/kalman.json --evaluation glr:2000000 --false-alarm 1e-3 -o ${_out}/x_glr2.json
  OUTPUTS ${_out}/x_glr2.json ERR_REGEX "--evaluation glr:W: W must be a whole number of samples >= 1 and <= 1000000" ERR_LINES 1 REQUIRES cli_kalman_design)
# Alarm SAMPLES beside the onsets (review b): for chi2:10 the exceedances cluster, so the onset rate
# (false_alarm_rate, about 0.04/s here) is not what theory promises; the alarm-sample rate is
# (theory 0.1/s at P = 1e-3, ts = 0.01; the regex asks 0.05 .. 0.2/s).
fdi_cli_test(evaluate_chi2_alarm_samples RC 0
  CMD evaluate ${_out}/kalman_chi2_10.json ${_np} --scenario ${_data}/noisy_scenario.toml --runs 2 --json
  OUT_REGEX "\"alarm_sample_fraction\": [0-9.e-]+,\n *\"alarm_sample_rate\": 0\\.(0[5-9]|1)[0-9]*,\n *\"alarm_samples\": [0-9]+,.*\"fault_free_samples\": [0-9]+,.*\"theory\": \\{\n *\"false_alarm_rate\": 0.1,"
  REQUIRES cli_kalman_chi2_10)
# The CUSUM's change-time estimate (issue 19): beside detection_delay, change_time_error {estimated,
# mean, mean_abs, max_abs, ci99} over the detected labels, and each outcome's change_time and its
# error change_time - start; the text report prints the same line. The fault scenario's step is
# found in both runs, its estimate within 0.5 s of the true onset.
fdi_cli_test(evaluate_cusum_change_time RC 0
  CMD evaluate ${_out}/kalman_cusum.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 2 --json
  OUT_REGEX "\"change_time_error\": \\{\n *\"ci99\": \\[\n *[0-9.e-]+,\n *[0-9.e-]+\n *\\],\n *\"estimated\": 2,\n *\"max_abs\": 0\\.[0-4][0-9]*,\n *\"mean\": -?[0-9.e-]+,\n *\"mean_abs\": [0-9.e-]+\n *\\},.*\"change_time\": [0-9.e-]+,\n *\"change_time_error\": -?[0-9.e-]+,\n *\"correct\""
  REQUIRES cli_kalman_cusum)
fdi_cli_test(evaluate_cusum_change_time_text RC 0
  CMD evaluate ${_out}/kalman_cusum.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 2
  OUT_REGEX "detection delay: mean [0-9.e-]+ s, max [0-9.e-]+ s\nchange-time estimate \\(CUSUM\\): error mean -?[0-9.e-]+ s, mean \\|error\\| [0-9.e-]+ s, max \\|error\\| [0-9.e-]+ s over 2 detections\n"
  REQUIRES cli_kalman_cusum)
# fdi plot --design (issue 19 item 3): the statistic J of each statistical row with its threshold
# (dashed), the panel naming the test; the threshold drawn is the trace's (h from theory here).
fdi_cli_test(plot_cusum_statistic RC 0
  CMD plot ${_out}/kalman_cusum_trace.csv --design ${_out}/kalman_cusum.json -o ${_out}/kalman_cusum_plot.svg
  OUTPUTS ${_out}/kalman_cusum_plot.svg
  FILE_REGEX ${_out}/kalman_cusum_plot.svg "stroke=\"#b2182b\" stroke-dasharray=\"1,2\".*J_kalman<tspan font-weight=\"normal\" fill=\"#333\">: two-sided CUSUM max\\(g\\+, g-\\), nu 1</tspan>.*threshold 6.44 \\(dashed\\); dotted: the change-time estimate of each alarm"
  REQUIRES cli_kalman_cusum_trace)
# The replay trace of a CUSUM design ends with change_<row> (the change-time estimate of the row's
# last alarm, empty before the first); a GLR design's trace ends with flags as before.
fdi_cli_test(replay_cusum_change_column RC 0
  CMD replay ${_out}/kalman_cusum.json ${_out}/kalman_log.csv -o ${_out}/kalman_cusum_trace2.csv
  OUTPUTS ${_out}/kalman_cusum_trace2.csv
  FILE_REGEX ${_out}/kalman_cusum_trace2.csv "^time,kalman\\[0\\],kalman\\[1\\],J_kalman,threshold_kalman,bit_kalman,detected,isolated,iso_f1,flags,change_kalman\n[^\n]*,0,\n.*\n[0-9.]+,[^\n]*,1,1,1,1,0,[0-9]+\\.[0-9]+\n"
  REQUIRES "cli_kalman_cusum;cli_kalman_log")
fdi_cli_test(replay_glr_no_change_column RC 0
  CMD replay ${_out}/kalman_glr.json ${_out}/kalman_log.csv -o ${_out}/kalman_glr_trace2.csv
  OUTPUTS ${_out}/kalman_glr_trace2.csv
  FILE_REGEX ${_out}/kalman_glr_trace2.csv "^time,kalman\\[0\\],kalman\\[1\\],J_kalman,threshold_kalman,bit_kalman,detected,isolated,iso_f1,flags\n"
  REQUIRES "cli_kalman_glr;cli_kalman_log")
fdi_cli_test(plot_glr_statistic RC 0
  CMD plot ${_out}/kalman_glr_trace.csv --design ${_out}/kalman_glr.json -o ${_out}/kalman_glr_plot.svg
  OUTPUTS ${_out}/kalman_glr_plot.svg
  FILE_REGEX ${_out}/kalman_glr_plot.svg "J_kalman<tspan font-weight=\"normal\" fill=\"#333\">: GLR of a mean change, window [0-9]+</tspan>.*threshold [0-9.]+ \\(dashed\\)"
  REQUIRES cli_kalman_glr_trace)
fdi_cli_test(plot_design_missing RC 2
  CMD plot ${_out}/kalman_cusum_trace.csv --design ${_out}/no_such_design.json -o ${_out}/x_plot_stat1.svg
  OUTPUTS ${_out}/x_plot_stat1.svg ERR_REGEX "no_such_design.json" ERR_LINES 1 REQUIRES cli_kalman_cusum_trace)
fdi_cli_test(plot_design_on_a_design RC 2
  CMD plot ${_out}/kalman_cusum.json --design ${_out}/kalman_cusum.json -o ${_out}/x_plot_stat2.svg
  OUTPUTS ${_out}/x_plot_stat2.svg ERR_REGEX "--design is for a replay trace" ERR_LINES 1 REQUIRES cli_kalman_cusum)
