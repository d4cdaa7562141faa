# fdi whiten (included by tests/cli/CMakeLists.txt after kalman_design.cmake, whose fault-free log of
# data/noisy_scenario.toml it uses; issue 19 item 1b, CONTRACTS section 11): an exact generator of
# data/noisy_plant.toml (2 residual outputs, order 3) whitened for that scenario's noise (process noise
# on w1, w2 and measurement noise) has, replayed on the fault-free log, identity covariance and no
# autocorrelation (check_whiteness.py, family-wise 99 % over 29501 samples) and its chi-square test at
# P = 1e-3 alarms at a rate in the 99 % binomial interval (check_false_alarm.py); the same generator
# before whitening fails the whiteness check. Thresholds from theory on a generator that is not
# whitened, and whitening for a scenario without noise, exit 2 with one line and write nothing.
set(_np ${_data}/noisy_plant.toml)
fdi_cli_test(whiten_exact_design RC 0 CMD design ${_np} --ts 0.01 --rdim 2 -o ${_out}/exact_noisy.json
  OUTPUTS ${_out}/exact_noisy.json SETUP cli_whiten_exact)
fdi_cli_test(whiten_exact RC 0
  CMD whiten ${_out}/exact_noisy.json ${_np} --scenario ${_data}/noisy_scenario.toml -o ${_out}/exact_white.json --json
  OUTPUTS ${_out}/exact_white.json
  OUT_REGEX "\"name\": \"r1\",\n *\"noise_order\": [0-9]+,\n *\"order\": [0-9]+,\n *\"order_before\": 3,.*\"static\": false"
  FILE_REGEX ${_out}/exact_white.json "\"whitened\": true,\n *\"whitened_for\": {\n *\"innovation_covariance\""
  REQUIRES cli_whiten_exact SETUP cli_whiten)
fdi_cli_test(whiten_thresholds_chi2 RC 0
  CMD thresholds ${_out}/exact_white.json --evaluation chi2:1 --false-alarm 1e-3 -o ${_out}/exact_white_chi2.json
  OUTPUTS ${_out}/exact_white_chi2.json OUT_REGEX "r1 +13.8155[0-9]* +2\n"
  REQUIRES cli_whiten SETUP cli_whiten_chi2)
fdi_cli_test(whiten_replay RC 0 CMD replay ${_out}/exact_white_chi2.json ${_out}/kalman_log.csv -o ${_out}/exact_white_trace.csv
  OUTPUTS ${_out}/exact_white_trace.csv REQUIRES "cli_whiten_chi2;cli_kalman_log" SETUP cli_whiten_trace)
fdi_cli_test(whiten_replay_raw RC 0 CMD replay ${_out}/exact_noisy.json ${_out}/kalman_log.csv -o ${_out}/exact_raw_trace.csv
  OUTPUTS ${_out}/exact_raw_trace.csv REQUIRES "cli_whiten_exact;cli_kalman_log" SETUP cli_whiten_raw_trace)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_whiten_white
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_whiteness.py ${_out}/exact_white_trace.csv r1 500)
  set_tests_properties(cli_whiten_white PROPERTIES LABELS cli FIXTURES_REQUIRED cli_whiten_trace)
  add_test(NAME cli_whiten_false_alarm_rate
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/exact_white_trace.csv r1 1e-3 500)
  set_tests_properties(cli_whiten_false_alarm_rate PROPERTIES LABELS cli FIXTURES_REQUIRED cli_whiten_trace)
  # The check has power: the residual before whitening is neither of unit covariance nor white.
  add_test(NAME cli_whiten_raw_not_white
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_whiteness.py ${_out}/exact_raw_trace.csv r1 500)
  set_tests_properties(cli_whiten_raw_not_white PROPERTIES LABELS cli WILL_FAIL TRUE FIXTURES_REQUIRED cli_whiten_raw_trace)
  add_test(NAME cli_whiten_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/exact_white_chi2.json)
  set_tests_properties(cli_whiten_design_schema PROPERTIES LABELS cli FIXTURES_REQUIRED cli_whiten_chi2)
endif()
fdi_cli_test(whiten_thresholds_not_whitened RC 2
  CMD thresholds ${_out}/exact_noisy.json --evaluation cusum:1 --false-alarm 1e-3 -o ${_out}/x_wh1.json
  OUTPUTS ${_out}/x_wh1.json
  ERR_REGEX "exact_noisy.json: residual_generators\\[0\\]: generator \"r1\" is not whitened: .*fdi whiten" ERR_LINES 1
  REQUIRES cli_whiten_exact)
fdi_cli_test(whiten_no_noise RC 2
  CMD whiten ${_out}/exact_noisy.json ${_np} --scenario ${_data}/noisy_scenario_quiet.toml -o ${_out}/x_wh2.json
  OUTPUTS ${_out}/x_wh2.json
  ERR_REGEX "exact_noisy.json: residual_generators\\[0\\] \\(r1\\): cannot be whitened for the noise of .*noisy_scenario_quiet.toml: the residual's stationary covariance is singular"
  ERR_LINES 1 REQUIRES cli_whiten_exact)
