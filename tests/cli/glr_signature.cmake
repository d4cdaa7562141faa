# The GLR of a fault signature (included by tests/cli/CMakeLists.txt after statistical_evaluation.cmake,
# whose Kalman design of data/noisy_plant.toml and fault-free log it uses; issue 19, CONTRACTS section
# 11): --evaluation glr:W:step:F / glr:W:ramp:F computes each generator's profile (its response to a
# unit step / ramp of F through the plant, fdi/evaluation/glr_profile.h) and sets the threshold to
# the upper P / W quantile of chi-square(1) (Bonferroni: chi2.isf(1e-3 / 20, 1) = 16.448110210008 and
# chi2.isf(1e-3 / 50, 1) = 18.189293484087663 by SciPy); the fault-free log alarms at most at P per
# sample; the fault log's detection carries the onset and size estimates (fdi replay --json); fdi
# evaluate reports the onset error. Bad input exits 2 with one line and writes nothing.
fdi_cli_test(thresholds_glr_step_theory RC 0
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:20:step:f1 --false-alarm 1e-3 -o ${_out}/kalman_glr_step.json --json
  OUTPUTS ${_out}/kalman_glr_step.json
  OUT_REGEX "\"degrees_of_freedom\": \\[\n *1.0\n *\\],.*\"evaluation\": \"glr\",.*\"fault\": \"f1\",.*\"shape\": \"step\",\n *\"size_se\": \\[\n *0\\.[0-9]+\n *\\],.*\"rule\": \"bonferroni_bound\".*\"thresholds\": \\[\n *16.44811021000[0-9]*\n *\\],\n *\"window\": 20"
  FILE_REGEX ${_out}/kalman_glr_step.json "\"kind\": \"glr\",\n *\"window\": 20,\n *\"fault\": \"f1\",\n *\"shape\": \"step\",\n *\"profile\": .\n"
  REQUIRES cli_kalman_design SETUP cli_kalman_glr_step)
fdi_cli_test(thresholds_glr_ramp_mtbfa RC 0
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:50:ramp:f1 --mtbfa 10 -o ${_out}/kalman_glr_ramp.json
  OUTPUTS ${_out}/kalman_glr_ramp.json
  OUT_REGEX "kalman +18.1893 +1\n.*size standard error [0-9.e+-]+ \\(a ramp of f1, 50 samples after the onset\\)\nGLR thresholds from theory: false-alarm probability at most 0.001 per sample \\(mtbfa 10 s\\)"
  FILE_REGEX ${_out}/kalman_glr_ramp.json "\"window\": 50,\n *\"fault\": \"f1\",\n *\"shape\": \"ramp\",\n *\"profile\": .\n"
  REQUIRES cli_kalman_design SETUP cli_kalman_glr_ramp)
fdi_cli_test(glr_fault_log RC 0 CMD simulate ${_np} --scenario ${_data}/noisy_scenario_fault.toml -o ${_out}/glr_fault_log.csv
  OUTPUTS ${_out}/glr_fault_log.csv SETUP cli_glr_fault_log)
# The step of 0.3 on y1 from 20 s: the detection's onset estimate within 0.1 s of 20 s, its size within 0.3 +- 0.15.
fdi_cli_test(replay_glr_step_fault_json RC 0 CMD replay ${_out}/kalman_glr_step.json ${_out}/glr_fault_log.csv --json
  OUT_REGEX "\"change_time\": (19\\.9|20\\.0)[0-9]*,\n *\"fault_size\": 0\\.(1[5-9]|2|3|4[0-4])[0-9]*,\n *\"kind\": \"detected\",\n *\"time\": 20\\."
  REQUIRES "cli_kalman_glr_step;cli_glr_fault_log")
fdi_cli_test(replay_glr_step RC 0 CMD replay ${_out}/kalman_glr_step.json ${_out}/kalman_log.csv -o ${_out}/kalman_glr_step_trace.csv
  OUTPUTS ${_out}/kalman_glr_step_trace.csv FILE_REGEX ${_out}/kalman_glr_step_trace.csv "flags,change_kalman\n"
  REQUIRES "cli_kalman_glr_step;cli_kalman_log" SETUP cli_kalman_glr_step_trace)
fdi_cli_test(evaluate_glr_step RC 0
  CMD evaluate ${_out}/kalman_glr_step.json ${_np} --scenario ${_data}/noisy_scenario_fault.toml --runs 5 --json
  OUT_REGEX "\"change_time_error\": \\{\n *\"ci99\": .*\"estimated\": 5,"
  REQUIRES cli_kalman_glr_step)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_glr_step_false_alarm_rate_at_most
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_false_alarm.py ${_out}/kalman_glr_step_trace.csv kalman 1e-3 500
            --at-most)
  set_tests_properties(cli_glr_step_false_alarm_rate_at_most PROPERTIES LABELS cli FIXTURES_REQUIRED cli_kalman_glr_step_trace)
  add_test(NAME cli_glr_step_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/kalman_glr_step.json ${_out}/kalman_glr_ramp.json)
  set_tests_properties(cli_glr_step_design_schema PROPERTIES LABELS cli FIXTURES_REQUIRED "cli_kalman_glr_step;cli_kalman_glr_ramp")
endif()
fdi_cli_test(thresholds_glr_step_unknown_fault RC 2
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:20:step:f9 --false-alarm 1e-3 -o ${_out}/x_glrs1.json
  OUTPUTS ${_out}/x_glrs1.json ERR_REGEX "--evaluation glr:W:step:F: \"f9\" is not a fault of .*kalman.json" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_step_window_0 RC 2
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:0:step:f1 --false-alarm 1e-3 -o ${_out}/x_glrs2.json
  OUTPUTS ${_out}/x_glrs2.json ERR_REGEX "--evaluation glr:W: W must be a whole number of samples >= 1" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_step_window_over_limit RC 2
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:1000001:step:f1 --false-alarm 1e-3 -o ${_out}/x_glrs3.json
  OUTPUTS ${_out}/x_glrs3.json ERR_REGEX "--evaluation glr:W: W must be a whole number of samples >= 1 and <= 1000000" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_step_no_model RC 2
  CMD thresholds ${_out}/kalman.json --evaluation glr:20:step:f1 --false-alarm 1e-3 -o ${_out}/x_glrs4.json
  OUTPUTS ${_out}/x_glrs4.json ERR_REGEX "--evaluation glr:W:step:F: give MODEL.toml" ERR_LINES 1 REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_bad_shape RC 2
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:20:sine:f1 --false-alarm 1e-3 -o ${_out}/x_glrs5.json
  OUTPUTS ${_out}/x_glrs5.json ERR_REGEX "--evaluation glr:W:SHAPE:F: SHAPE must be step or ramp" ERR_LINES 1
  REQUIRES cli_kalman_design)
# The profile is computed only with thresholds from theory: a Monte Carlo or --logs run exits 2.
fdi_cli_test(thresholds_glr_ramp_monte_carlo RC 2
  CMD thresholds ${_out}/kalman.json ${_np} --evaluation glr:20:ramp:f1 --runs 3 --scenario ${_data}/noisy_scenario.toml
      -o ${_out}/x_glrs7.json
  OUTPUTS ${_out}/x_glrs7.json ERR_REGEX "--evaluation glr:W:SHAPE:F: only with --false-alarm or --mtbfa" ERR_LINES 1
  REQUIRES cli_kalman_design)
fdi_cli_test(thresholds_glr_step_logs RC 2
  CMD thresholds ${_out}/kalman.json --evaluation glr:20:step:f1 --logs ${_out}/kalman_log.csv -o ${_out}/x_glrs8.json
  OUTPUTS ${_out}/x_glrs8.json ERR_REGEX "--evaluation glr:W:SHAPE:F: only with --false-alarm or --mtbfa" ERR_LINES 1
  REQUIRES "cli_kalman_design;cli_kalman_log")
# A fault no sensor sees: its profile through the innovation is zero.
set(_npb ${_data}/noisy_plant_blind_fault.toml)
fdi_cli_test(design_kalman_blind_fault RC 0
  CMD design ${_npb} --method kalman --noise-from ${_data}/noisy_scenario.toml -o ${_out}/kalman_blind.json
  OUTPUTS ${_out}/kalman_blind.json SETUP cli_kalman_blind)
fdi_cli_test(thresholds_glr_step_unseen_fault RC 2
  CMD thresholds ${_out}/kalman_blind.json ${_npb} --evaluation glr:20:step:f2 --false-alarm 1e-3 -o ${_out}/x_glrs6.json
  OUTPUTS ${_out}/x_glrs6.json
  ERR_REGEX "kalman_blind.json: residual_generators\\[0\\]: generator \"kalman\" does not see fault \"f2\": its step response over 20 samples is zero"
  ERR_LINES 1 REQUIRES cli_kalman_blind)
