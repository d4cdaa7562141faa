# fdi design --method kalman (included by tests/cli/CMakeLists.txt; issue 19, CONTRACTS section 11):
# the whitened Kalman innovation of data/noisy_plant.toml with the covariances of a scenario's
# [noise] (process noise on w, measurement noise on y); a fault-free log of that scenario replayed
# through the runtime gives a residual with identity covariance and no autocorrelation
# (check_whiteness.py, family-wise 99 % bounds over 29501 samples), and the filter of a mismatched
# noise model does not; bad input exits 2 naming the file and key and writes nothing.
set(_np ${_data}/noisy_plant.toml)
fdi_cli_test(design_kalman_json RC 0
  CMD design ${_np} --method kalman --noise-from ${_data}/noisy_scenario.toml -o ${_out}/kalman.json --json
  OUTPUTS ${_out}/kalman.json OUT_REGEX "\"method\": \"kalman\".*\"riccati_status\": \"solved\""
  FILE_REGEX ${_out}/kalman.json "\"method\": \"kalman\".*\"name\": \"kalman\",\n *\"signature\": \\[1\\],\n *\"order\": 3.*\"domain\": \"discrete\",\n *\"ts\": 0.01"
  SETUP cli_kalman_design)
fdi_cli_test(design_kalman_mismatched RC 0
  CMD design ${_np} --method kalman --noise-from ${_data}/noisy_scenario_mismatched.toml -o ${_out}/kalman_mismatched.json
  OUTPUTS ${_out}/kalman_mismatched.json OUT_REGEX "whitened Kalman innovation \\(order 3, 2 outputs\\) at ts = 0.01 s"
  SETUP cli_kalman_mismatched)
fdi_cli_test(design_kalman_log RC 0 CMD simulate ${_np} --scenario ${_data}/noisy_scenario.toml -o ${_out}/kalman_log.csv
  OUTPUTS ${_out}/kalman_log.csv SETUP cli_kalman_log)
fdi_cli_test(design_kalman_replay RC 0 CMD replay ${_out}/kalman.json ${_out}/kalman_log.csv -o ${_out}/kalman_trace.csv
  OUTPUTS ${_out}/kalman_trace.csv REQUIRES "cli_kalman_design;cli_kalman_log" SETUP cli_kalman_trace)
fdi_cli_test(design_kalman_replay_mismatched RC 0
  CMD replay ${_out}/kalman_mismatched.json ${_out}/kalman_log.csv -o ${_out}/kalman_trace_mismatched.csv
  OUTPUTS ${_out}/kalman_trace_mismatched.csv REQUIRES "cli_kalman_mismatched;cli_kalman_log"
  SETUP cli_kalman_trace_mismatched)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_kalman_innovation_white
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_whiteness.py ${_out}/kalman_trace.csv kalman 500)
  set_tests_properties(cli_kalman_innovation_white PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_trace)
  # The check has power: the filter of the wrong noise model leaves a correlated innovation.
  add_test(NAME cli_kalman_innovation_mismatched_not_white
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_whiteness.py ${_out}/kalman_trace_mismatched.csv
            kalman 500)
  set_tests_properties(cli_kalman_innovation_mismatched_not_white PROPERTIES LABELS cli WILL_FAIL TRUE
                       FIXTURES_REQUIRED cli_kalman_trace_mismatched)
  add_test(NAME cli_kalman_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/kalman.json)
  set_tests_properties(cli_kalman_design_schema PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_design)
endif()
fdi_cli_test(design_kalman_singular_measurement_noise RC 2
  CMD design ${_np} --method kalman --noise-from ${_data}/noisy_scenario_no_sensor_noise.toml -o ${_out}/x_kal1.json
  OUTPUTS ${_out}/x_kal1.json
  ERR_REGEX "noisy_scenario_no_sensor_noise.toml: noise: the measurement noise covariance is singular" ERR_LINES 1)
fdi_cli_test(design_kalman_needs_ts RC 2 CMD design ${_np} --method kalman -o ${_out}/x_kal2.json
  OUTPUTS ${_out}/x_kal2.json ERR_REGEX "continuous-time; give --noise-from SCEN.toml \\(its ts\\) or --ts" ERR_LINES 1)
fdi_cli_test(design_kalman_noise_from_alone RC 2
  CMD design ${_np} --noise-from ${_data}/noisy_scenario.toml -o ${_out}/x_kal3.json
  OUTPUTS ${_out}/x_kal3.json ERR_REGEX "--noise-from: only with --method kalman" ERR_LINES 1)
fdi_cli_test(design_kalman_other_options RC 2
  CMD design ${_np} --method kalman --noise-from ${_data}/noisy_scenario.toml --faults f1 -o ${_out}/x_kal4.json
  OUTPUTS ${_out}/x_kal4.json ERR_REGEX "--method kalman: --faults.* do not apply" ERR_LINES 1)
fdi_cli_test(design_kalman_scenario_bad_noise_name RC 2
  CMD design ${_np} --method kalman --noise-from ${_data}/noisy_scenario_bad_name.toml -o ${_out}/x_kal5.json
  OUTPUTS ${_out}/x_kal5.json
  ERR_REGEX "noisy_scenario_bad_name.toml: noise.w3: the model .* has no output \"w3\" \\(nor a w input of that name\\)" ERR_LINES 1)

# Thresholds from theory (--evaluation chi2:N with --false-alarm P per sample or --mtbfa T): the
# chi-square quantile of N p degrees of freedom, no runs; the measured false-alarm rate of the
# fault-free log at P = 1e-3 (N = 1: independent samples) lies in its 99 % binomial interval
# (check_false_alarm.py), and the design of P = 1e-2 (--mtbfa 1 s at ts = 0.01 s) does not.
fdi_cli_test(thresholds_chi2_theory RC 0
  CMD thresholds ${_out}/kalman.json --evaluation chi2:1 --false-alarm 1e-3 -o ${_out}/kalman_chi2.json --json
  OUTPUTS ${_out}/kalman_chi2.json
  OUT_REGEX "\"degrees_of_freedom\": .\n *2.0\n *.,.*\"evaluation\": \"chi2\",.*\"false_alarm_rate\": 0.001,\n *\"mtbfa\": 10.0.*\"thresholds\": .\n *13.8155105579642"
  FILE_REGEX ${_out}/kalman_chi2.json "\"evaluation\": {\"kind\": \"chi2\", \"window\": 1},\n *\"threshold\": 13.8155"
  REQUIRES cli_kalman_design SETUP cli_kalman_chi2)
fdi_cli_test(thresholds_chi2_mtbfa RC 0
  CMD thresholds ${_out}/kalman.json --evaluation chi2:1 --mtbfa 1 -o ${_out}/kalman_chi2_mtbfa.json
  OUTPUTS ${_out}/kalman_chi2_mtbfa.json OUT_REGEX "false-alarm probability 0.01 per sample \\(mtbfa 1 s\\)"
  REQUIRES cli_kalman_design SETUP cli_kalman_chi2_mtbfa)
fdi_cli_test(thresholds_chi2_window RC 0
  CMD thresholds ${_out}/kalman.json --evaluation chi2:10 --false-alarm 1e-3 -o ${_out}/kalman_chi2_10.json
  OUTPUTS ${_out}/kalman_chi2_10.json OUT_REGEX "kalman +45.3147[0-9]* +20\n"
  REQUIRES cli_kalman_design SETUP cli_kalman_chi2_10)
fdi_cli_test(replay_chi2 RC 0 CMD replay ${_out}/kalman_chi2.json ${_out}/kalman_log.csv -o ${_out}/kalman_chi2_trace.csv
  OUTPUTS ${_out}/kalman_chi2_trace.csv REQUIRES "cli_kalman_chi2;cli_kalman_log" SETUP cli_kalman_chi2_trace)
fdi_cli_test(replay_chi2_mtbfa RC 0
  CMD replay ${_out}/kalman_chi2_mtbfa.json ${_out}/kalman_log.csv -o ${_out}/kalman_chi2_mtbfa_trace.csv
  OUTPUTS ${_out}/kalman_chi2_mtbfa_trace.csv REQUIRES "cli_kalman_chi2_mtbfa;cli_kalman_log"
  SETUP cli_kalman_chi2_mtbfa_trace)
fdi_cli_test(export_c_chi2 RC 0 CMD export-c ${_out}/kalman_chi2_10.json -o ${_out}/kalman_chi2.c --symbol kalman_design
  OUTPUTS ${_out}/kalman_chi2.c FILE_REGEX ${_out}/kalman_chi2.c "{FDI_EVAL_CHI2, [^}]*, 10, NULL, 0, FDI_PROFILE_STEP}" REQUIRES cli_kalman_chi2_10)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_chi2_false_alarm_rate
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_chi2_trace.csv
            kalman 1e-3 500)
  set_tests_properties(cli_chi2_false_alarm_rate PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_chi2_trace)
  add_test(NAME cli_chi2_false_alarm_rate_other_p
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py
            ${_out}/kalman_chi2_mtbfa_trace.csv kalman 1e-3 500)
  set_tests_properties(cli_chi2_false_alarm_rate_other_p PROPERTIES LABELS cli WILL_FAIL TRUE
                       FIXTURES_REQUIRED cli_kalman_chi2_mtbfa_trace)
  add_test(NAME cli_chi2_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/kalman_chi2_10.json)
  set_tests_properties(cli_chi2_design_schema PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_chi2_10)
endif()
fdi_cli_test(thresholds_chi2_bad_window RC 2
  CMD thresholds ${_out}/kalman.json --evaluation chi2:0 --false-alarm 1e-3 -o ${_out}/x_kal6.json
  OUTPUTS ${_out}/x_kal6.json ERR_REGEX "--evaluation chi2:N: N must be a whole number of samples >= 1" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_mtbfa_needs_chi2 RC 2 CMD thresholds ${_out}/kalman.json --mtbfa 5 -o ${_out}/x_kal7.json
  OUTPUTS ${_out}/x_kal7.json ERR_REGEX "--mtbfa: only with --evaluation chi2:N" ERR_LINES 1 REQUIRES cli_kalman_design)
