# End-to-end runs of the fdi command (simulate, thresholds, replay, plot, evaluate, export-c):
# outputs, exit codes (0 ok, 2 bad input with a one-line message, 1 numerical failure) and
# "whole or not at all" (a failing run leaves no output file). Each test is run.cmake on one
# command line; the pipeline tests are chained with ctest fixtures.
if(NOT TARGET fdi OR NOT TARGET fdi::evaluation)
  return()
endif()
set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${_out})
set(_designs ${PROJECT_SOURCE_DIR}/designs)

# fdi_cli_test(<name> RC <status> CMD <args...> [OUTPUTS <files...>] [OUT_REGEX re] [ERR_REGEX re]
#              [ERR_LINES n] [FILE_REGEX path re] [SETUP fixture] [REQUIRES fixtures...])
function(fdi_cli_test name)
  cmake_parse_arguments(T "" "RC;OUT_REGEX;ERR_REGEX;ERR_LINES;SETUP" "CMD;OUTPUTS;FILE_REGEX;REQUIRES" ${ARGN})
  list(JOIN T_CMD "|" _cmd)
  set(_args -DCMD=$<TARGET_FILE:fdi>|${_cmd} -DRC=${T_RC})
  if(T_OUTPUTS)
    list(JOIN T_OUTPUTS "|" _o)
    list(APPEND _args -DOUTPUTS=${_o})
  endif()
  foreach(k OUT_REGEX ERR_REGEX ERR_LINES)
    if(DEFINED T_${k})
      list(APPEND _args "-D${k}=${T_${k}}")
    endif()
  endforeach()
  if(T_FILE_REGEX)
    list(JOIN T_FILE_REGEX "|" _f)
    list(APPEND _args "-DFILE_REGEX=${_f}")
  endif()
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} ${_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS cli)
  if(T_SETUP)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
  if(T_REQUIRES)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED "${T_REQUIRES}")
  endif()
endfunction()

# ---- the pipeline on the small plant ------------------------------------------------------------
fdi_cli_test(simulate RC 0 CMD simulate ${_data}/plant.toml --scenario ${_data}/scenario.toml -o ${_out}/log.csv
  OUTPUTS ${_out}/log.csv OUT_REGEX "wrote .*log.csv: 1001 samples of time, y1, y2, u"
  FILE_REGEX ${_out}/log.csv "^time,y1,y2,u\n0,"
  SETUP cli_log)
fdi_cli_test(simulate_json RC 0 CMD simulate ${_data}/plant.toml --scenario ${_data}/scenario.toml -o ${_out}/log2.csv --json
  OUTPUTS ${_out}/log2.csv OUT_REGEX "\"samples\": 1001.*\"seed\": 5")
fdi_cli_test(thresholds RC 0
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 40 --margin 1.3
      --threads 2 -o ${_out}/design_thr.json
  OUTPUTS ${_out}/design_thr.json OUT_REGEX "40 fault-free runs, margin 1.3"
  FILE_REGEX ${_out}/design_thr.json "\"method\": \"zoh\".*\"threshold\": [0-9]"
  SETUP cli_design)
fdi_cli_test(thresholds_json RC 0
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 8 --threads 1
      --json -o ${_out}/design_thr1.json
  OUTPUTS ${_out}/design_thr1.json OUT_REGEX "\"rows\": \\[\n *\"r1\",\n *\"r2\",\n *\"r12\"")
fdi_cli_test(thresholds_from_logs RC 0
  CMD thresholds ${_data}/design.json --logs ${_out}/log.csv --ts 0.01 -o ${_out}/design_logs.json
  OUTPUTS ${_out}/design_logs.json OUT_REGEX "1 fault-free runs" REQUIRES cli_log)
fdi_cli_test(replay_json RC 0 CMD replay ${_out}/design_thr.json ${_out}/log.csv --json -o ${_out}/trace.csv
  OUTPUTS ${_out}/trace.csv
  OUT_REGEX "\"kind\": \"detected\",\n *\"time\": 4\\.[0-9]*.*\"faults\": \\[\n *\"f1\"\n *\\],\n *\"kind\": \"isolated\""
  REQUIRES "cli_log;cli_design" SETUP cli_trace)
fdi_cli_test(replay_text RC 0 CMD replay ${_out}/design_thr.json ${_out}/log.csv
  OUT_REGEX "isolated  f1\n.*cleared" REQUIRES "cli_log;cli_design")
fdi_cli_test(replay_nan_cells RC 0 CMD replay ${_out}/design_thr.json ${_data}/log_with_nan.csv
  OUT_REGEX "4 samples, 1 with missing values" REQUIRES cli_design)
fdi_cli_test(plot_residuals RC 0 CMD plot ${_out}/trace.csv --scenario ${_data}/scenario.toml -o ${_out}/residuals.svg
  OUTPUTS ${_out}/residuals.svg FILE_REGEX ${_out}/residuals.svg "^<svg.*>f1</text>.*>J_r1</text>.*>J_r12</text>" REQUIRES cli_trace)
fdi_cli_test(plot_matrices RC 0 CMD plot ${_out}/design_thr.json -o ${_out}/matrices.svg
  OUTPUTS ${_out}/matrices.svg FILE_REGEX ${_out}/matrices.svg "signature matrix" REQUIRES cli_design)
fdi_cli_test(evaluate RC 0 CMD evaluate ${_out}/design_thr.json ${_data}/plant.toml --scenario ${_data}/scenario.toml
      --runs 5 --grace 0.5 --json
  OUT_REGEX "\"detected\": 5,.*\"false_alarms\": 0,.*\"missed\": 0" REQUIRES cli_design)
fdi_cli_test(evaluate_logs RC 0 CMD evaluate ${_out}/design_thr.json --logs ${_out}/log.csv --labels ${_data}/scenario.toml
  OUT_REGEX "1 runs, 1 labelled faults: 1 detected, 0 missed" REQUIRES "cli_log;cli_design")
fdi_cli_test(export_c RC 0 CMD export-c ${_out}/design_thr.json -o ${_out}/design.c --symbol plant_design
  OUTPUTS ${_out}/design.c FILE_REGEX ${_out}/design.c "plant_design\\(void\\)" REQUIRES cli_design)
# A committed design with a shared realization (fdi design --all --minimal-bank of plant.toml; also a
# fuzz seed of the runtime and engine design readers): its C form carries the shared system.
fdi_cli_test(export_c_shared_realization RC 0 CMD export-c ${_data}/shared_bank_design.json -o ${_out}/shared_bank.c
  OUTPUTS ${_out}/shared_bank.c FILE_REGEX ${_out}/shared_bank.c "static const fdi_shared_desc design_shared")

# ---- bad inputs: exit 2, one line on stderr, nothing written -------------------------------------
fdi_cli_test(simulate_bad_scenario RC 2 CMD simulate ${_data}/plant.toml --scenario ${_data}/bad_scenario.toml -o ${_out}/x1.csv
  OUTPUTS ${_out}/x1.csv ERR_REGEX "bad_scenario.toml: nosie: unknown key \\(did you mean 'noise'\\?\\)" ERR_LINES 1)
fdi_cli_test(simulate_wrong_model RC 2 CMD simulate ${_designs}/vehicle/model.toml --scenario ${_data}/scenario.toml -o ${_out}/x2.csv
  OUTPUTS ${_out}/x2.csv ERR_REGEX "scenario.toml: inputs.u: the model .* has no input \"u\"" ERR_LINES 1)
fdi_cli_test(simulate_no_directory RC 2 CMD simulate ${_data}/plant.toml --scenario ${_data}/scenario.toml -o ${_out}/nodir/x.csv
  ERR_REGEX "nodir/x.csv: the directory does not exist" ERR_LINES 1)
# Closed loop ([controller], docs/scenario_file.md): the printed pendulum with the proposed LQR gain;
# the rig gain does not stabilise the printed model: refused (exit 2), and with --allow-unstable the
# simulation overflows (a numerical failure, exit 1); neither writes the log.
fdi_cli_test(simulate_closed_loop RC 0
  CMD simulate ${_designs}/pendulum/model.toml --scenario ${_designs}/pendulum/scenario_closed_loop.toml -o ${_out}/pendulum_cl.csv
  OUTPUTS ${_out}/pendulum_cl.csv OUT_REGEX "9001 samples of time, x_m, theta_m, xdot_m, thetadot_m, V")
fdi_cli_test(simulate_closed_loop_unstable RC 2
  CMD simulate ${_designs}/pendulum/model.toml --scenario ${_designs}/pendulum/scenario_phys_closed_loop.toml -o ${_out}/x_cl1.csv
  OUTPUTS ${_out}/x_cl1.csv ERR_REGEX "scenario_phys_closed_loop.toml: controller: the closed loop is unstable" ERR_LINES 1)
fdi_cli_test(simulate_closed_loop_overflow RC 1
  CMD simulate ${_designs}/pendulum/model.toml --scenario ${_designs}/pendulum/scenario_phys_closed_loop.toml -o ${_out}/x_cl2.csv
      --allow-unstable
  OUTPUTS ${_out}/x_cl2.csv ERR_REGEX "the simulation overflowed at t = " ERR_LINES 1)
fdi_cli_test(thresholds_bad_design RC 2
  CMD thresholds ${_data}/bad_design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 2 -o ${_out}/x3.json
  OUTPUTS ${_out}/x3.json ERR_REGEX "bad_design.json: residual_generators\\[0\\].signature: 3 bits for 2 faults" ERR_LINES 1)
fdi_cli_test(thresholds_needs_a_source RC 2 CMD thresholds ${_data}/design.json -o ${_out}/x4.json
  OUTPUTS ${_out}/x4.json ERR_REGEX "give MODEL.toml and --scenario" ERR_LINES 1)
fdi_cli_test(replay_missing_column RC 2 CMD replay ${_out}/design_thr.json ${_data}/bad_log_missing_column.csv -o ${_out}/x5.csv
  OUTPUTS ${_out}/x5.csv ERR_REGEX "bad_log_missing_column.csv: line 1: missing column \"y2\" that the design reads"
  ERR_LINES 1 REQUIRES cli_design)
fdi_cli_test(replay_sample_time RC 2 CMD replay ${_out}/design_thr.json ${_data}/bad_log_sample_time.csv -o ${_out}/x6.csv
  OUTPUTS ${_out}/x6.csv ERR_REGEX "sample time 0.02 s differs from the design's 0.01 s.*--resample" ERR_LINES 1
  REQUIRES cli_design)
fdi_cli_test(replay_resample RC 0 CMD replay ${_out}/design_thr.json ${_data}/bad_log_sample_time.csv --resample
  OUT_REGEX "7 samples \\(resampled\\)" REQUIRES cli_design)
fdi_cli_test(replay_truncated RC 2 CMD replay ${_out}/design_thr.json ${_data}/bad_log_truncated.csv -o ${_out}/x7.csv
  OUTPUTS ${_out}/x7.csv ERR_REGEX "bad_log_truncated.csv: line 4: 3 fields, the header has 4 \\(the file is truncated\\)"
  ERR_LINES 1 REQUIRES cli_design)
fdi_cli_test(replay_bad_cell RC 2 CMD replay ${_out}/design_thr.json ${_data}/bad_log_cell.csv
  ERR_REGEX "bad_log_cell.csv: line 3, column \"y2\": not a number: \"abc\"" ERR_LINES 1 REQUIRES cli_design)
fdi_cli_test(replay_continuous_design RC 2 CMD replay ${_data}/design.json ${_out}/log.csv
  ERR_REGEX "design.json: residual_generators\\[0\\].domain: continuous-time.*--ts" ERR_LINES 1 REQUIRES cli_log)
fdi_cli_test(replay_bad_design RC 2 CMD replay ${_data}/bad_design.json ${_out}/log.csv
  ERR_REGEX "bad_design.json: residual_generators\\[0\\].signature: 3 bits for 2 faults" ERR_LINES 1 REQUIRES cli_log)
fdi_cli_test(plot_missing_column RC 2 CMD plot ${_out}/trace.csv --columns J_nope -o ${_out}/x8.svg
  OUTPUTS ${_out}/x8.svg ERR_REGEX "no column \"J_nope\"" ERR_LINES 1 REQUIRES cli_trace)
fdi_cli_test(evaluate_bad_log RC 2 CMD evaluate ${_out}/design_thr.json --logs ${_data}/bad_log_truncated.csv
      --labels ${_data}/scenario.toml
  ERR_REGEX "truncated" ERR_LINES 1 REQUIRES cli_design)

# ---- the vehicle of Ho & Ossmann 2014 with the hand-built bank (the stand-in for fdi design/select) -------
# Design, thresholds from 100 fault-free runs, the paper's test case, replay: the yaw-rate fault is
# isolated to f_r; both faults are detected over 10 runs without false alarm (the torque fault is
# not isolated by this bank: tests/unit/evaluation/pipeline_test.cpp says why).
add_executable(fdi_test_hand_design make_hand_design.cpp)
target_include_directories(fdi_test_hand_design PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/evaluation)
target_link_libraries(fdi_test_hand_design PRIVATE fdi::export)
fdi_set_warnings(fdi_test_hand_design)
add_test(NAME cli_vehicle_design
  COMMAND fdi_test_hand_design vehicle ${_designs}/vehicle/model.toml ${_out}/vehicle_design.json)
set_tests_properties(cli_vehicle_design PROPERTIES LABELS cli FIXTURES_SETUP cli_vehicle_design)
fdi_cli_test(vehicle_thresholds RC 0
  CMD thresholds ${_out}/vehicle_design.json ${_designs}/vehicle/model.toml
      --scenario ${_designs}/vehicle/scenario_faultfree.toml --runs 100 --margin 1.5 -o ${_out}/vehicle_thr.json
  OUTPUTS ${_out}/vehicle_thr.json OUT_REGEX "100 fault-free runs" REQUIRES cli_vehicle_design SETUP cli_vehicle_thr)
fdi_cli_test(vehicle_simulate RC 0
  CMD simulate ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml -o ${_out}/vehicle_log.csv
  OUTPUTS ${_out}/vehicle_log.csv SETUP cli_vehicle_log)
fdi_cli_test(vehicle_replay RC 0 CMD replay ${_out}/vehicle_thr.json ${_out}/vehicle_log.csv --json
  OUT_REGEX "\"faults\": \\[\n *\"f_r\"\n *\\]"
  REQUIRES "cli_vehicle_thr;cli_vehicle_log")
fdi_cli_test(vehicle_evaluate RC 0
  CMD evaluate ${_out}/vehicle_thr.json ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml
      --scenario ${_designs}/vehicle/scenario_faultfree.toml --runs 10 --grace 0.5 --json
  OUT_REGEX "\"detected\": 20,.*\"false_alarms\": 0,.*\"missed\": 0" REQUIRES cli_vehicle_thr)

# ---- the pendulum of Tan & Habib: the reconstruction observer (hand-built from the printed model) --
add_test(NAME cli_pendulum_design
  COMMAND fdi_test_hand_design pendulum ${_designs}/pendulum/model.toml ${_out}/pendulum_design.json)
set_tests_properties(cli_pendulum_design PROPERTIES LABELS cli FIXTURES_SETUP cli_pendulum_design)
fdi_cli_test(pendulum_thresholds RC 0
  CMD thresholds ${_out}/pendulum_design.json ${_designs}/pendulum/model.toml --scenario ${_designs}/pendulum/scenario.toml
      --runs 20 --margin 1.5 -o ${_out}/pendulum_thr.json
  OUTPUTS ${_out}/pendulum_thr.json OUT_REGEX "uio.f_theta" REQUIRES cli_pendulum_design SETUP cli_pendulum_thr)
fdi_cli_test(pendulum_simulate RC 0
  CMD simulate ${_designs}/pendulum/model.toml --scenario ${_designs}/pendulum/scenario.toml -o ${_out}/pendulum_log.csv
  OUTPUTS ${_out}/pendulum_log.csv SETUP cli_pendulum_log)
fdi_cli_test(pendulum_replay RC 0 CMD replay ${_out}/pendulum_thr.json ${_out}/pendulum_log.csv --json -o ${_out}/pendulum_trace.csv
  OUTPUTS ${_out}/pendulum_trace.csv OUT_REGEX "\"faults\": \\[\n *\"f_theta\"\n *\\],\n *\"kind\": \"isolated\",\n *\"time\": 2[0-9]\\."
  REQUIRES "cli_pendulum_thr;cli_pendulum_log" SETUP cli_pendulum_trace)
fdi_cli_test(pendulum_plot RC 0
  CMD plot ${_out}/pendulum_trace.csv --scenario ${_designs}/pendulum/scenario.toml --columns uio.f_theta,J_uio.f_theta
      -o ${_out}/pendulum.svg
  OUTPUTS ${_out}/pendulum.svg FILE_REGEX ${_out}/pendulum.svg "injected fault" REQUIRES cli_pendulum_trace)

# The designs the engine wrote above validate against the runtime's JSON Schema (skipped without
# the jsonschema module).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_written_designs_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_out}/design_thr.json ${_out}/vehicle_thr.json)
  set_tests_properties(cli_written_designs_schema PROPERTIES LABELS cli SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED "cli_design;cli_vehicle_thr")
endif()

# Evaluation and decision set by fdi thresholds (Ho & Ossmann eq. 6 filter, nearest signatures).
fdi_cli_test(thresholds_evaluation_filter RC 0
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 4
      --evaluation filter:0.5,1,2 --decision hamming --hold 0.1 -o ${_out}/design_filter.json
  OUTPUTS ${_out}/design_filter.json
  FILE_REGEX ${_out}/design_filter.json "\"kind\": *\"filter\"[^}]*\"alpha\": *0.5")
fdi_cli_test(thresholds_decision_hamming RC 0
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 4
      --decision hamming --hold 0.1 -o ${_out}/design_hamming.json
  OUTPUTS ${_out}/design_hamming.json FILE_REGEX ${_out}/design_hamming.json "\"method\": *\"hamming\"")
fdi_cli_test(thresholds_bad_evaluation RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 2
      --evaluation filter:1,2 -o ${_out}/x_eval.json
  ERR_REGEX "--evaluation filter:alpha,beta,gamma: three numbers" ERR_LINES 1)
fdi_cli_test(thresholds_bad_decision RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 2
      --decision vote -o ${_out}/x_dec.json
  ERR_REGEX "--decision: expected exact or hamming" ERR_LINES 1)

# ---- fdi select / merge on the vehicle (Ho & Ossmann 2014), small budget -------------------------
set(_sel_opts --budget 40 --polish 0 --tune-budget 0)
fdi_cli_test(select_vehicle RC 0
  CMD select ${_designs}/vehicle/model.toml ${_sel_opts} --threads 2 --json -o ${_out}/select.json
  OUTPUTS ${_out}/select.json
  OUT_REGEX "\"isolation_matrix\""
  FILE_REGEX ${_out}/select.json "\"selection\"")
fdi_cli_test(select_shard1 RC 0
  CMD select ${_designs}/vehicle/model.toml ${_sel_opts} --shard 1/2 -o ${_out}/select_part1.json
  OUTPUTS ${_out}/select_part1.json SETUP cli_select_part1)
fdi_cli_test(select_shard2 RC 0
  CMD select ${_designs}/vehicle/model.toml ${_sel_opts} --shard 2/2 -o ${_out}/select_part2.json
  OUTPUTS ${_out}/select_part2.json SETUP cli_select_part2)
fdi_cli_test(merge_shards RC 0
  CMD merge ${_out}/select_part1.json ${_out}/select_part2.json --json -o ${_out}/select_merged.json
  OUTPUTS ${_out}/select_merged.json OUT_REGEX "\"isolation_matrix\""
  REQUIRES "cli_select_part1;cli_select_part2")
fdi_cli_test(merge_missing_shard RC 2
  CMD merge ${_out}/select_part1.json -o ${_out}/select_merged_bad.json
  ERR_LINES 1 REQUIRES cli_select_part1)
fdi_cli_test(select_bad_shard RC 2
  CMD select ${_designs}/vehicle/model.toml --shard 3/2 -o ${_out}/select_bad.json
  ERR_REGEX "--shard: need 1 <= k <= N" ERR_LINES 1)
# --rank noise-margin and its options: usage errors before any design, nothing written.
set(_nm select ${_designs}/vehicle/model.toml --rank noise-margin --noise-from ${_designs}/vehicle/scenario.toml)
fdi_cli_test(select_noise_without_scenario RC 2
  CMD select ${_designs}/vehicle/model.toml --rank noise-margin -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--rank noise-margin: needs --noise-from" ERR_LINES 1)
fdi_cli_test(select_noise_options_without_rank RC 2
  CMD select ${_designs}/vehicle/model.toml --fault-size f_TML=160 -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "only with --rank noise-margin" ERR_LINES 1)
fdi_cli_test(select_noise_peak_zero RC 2
  CMD ${_nm} --noise-peak 0 -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--noise-peak: must be positive" ERR_LINES 1)
fdi_cli_test(select_fault_size_unknown RC 2
  CMD ${_nm} --fault-size f_nope=1 -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--fault-size: 'f_nope' is not a fault of the model" ERR_LINES 1)
fdi_cli_test(select_fault_size_spaces_and_twice RC 2
  CMD ${_nm} "--fault-size= f_TML = 160, f_TML=80" -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--fault-size: f_TML given twice" ERR_LINES 1)
fdi_cli_test(select_fault_size_not_positive RC 2
  CMD ${_nm} --fault-size f_TML=-1 -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--fault-size: f_TML: expected one positive size" ERR_LINES 1)
fdi_cli_test(select_fault_size_no_equals RC 2
  CMD ${_nm} --fault-size f_TML -o ${_out}/select_nm.json OUTPUTS ${_out}/select_nm.json
  ERR_REGEX "--fault-size: expected name=size, found 'f_TML'" ERR_LINES 1)

# ---- fdi select on a generated problem (bench/selection/generate_problem.cpp, issue 21) ----------------
# Built here so that CI (no benchmarks) builds it too: 12 thermal zones with 12 faults, seed 1, so that the
# generator cannot rot. Its bad arguments: one line, exit 2, no file.
add_executable(fdi_generate_problem ${PROJECT_SOURCE_DIR}/bench/selection/generate_problem.cpp)
fdi_set_warnings(fdi_generate_problem)
set(_gen -DCMD=$<TARGET_FILE:fdi_generate_problem>)
add_test(NAME cli_generate_problem COMMAND ${CMAKE_COMMAND} ${_gen}|--zones|12|--faults|12|--actuators|4|--disturbances|6|--uncertain|6|--seed|1|-o|${_out}/generated.toml
  -DRC=0 -DOUTPUTS=${_out}/generated.toml "-DFILE_REGEX=${_out}/generated.toml|n = 12, 12 faults" -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(cli_generate_problem PROPERTIES LABELS cli FIXTURES_SETUP cli_generated_problem)
string(REPEAT "\n *\"f_[A-Za-z0-9_]+\"," 11 _eleven)
fdi_cli_test(select_generated RC 0
  CMD select ${_out}/generated.toml --budget 20 --polish 0 --grid 2 --tune-budget 0 --threads 2 --json -o ${_out}/select_generated.json
  OUTPUTS ${_out}/select_generated.json REQUIRES cli_generated_problem SETUP cli_select_generated
  # last: the regex's unbalanced [ would swallow the arguments after it (CMake list brackets)
  OUT_REGEX "\"candidates\": \\[\n    {.*\n  \"faults\": \\[${_eleven}\n *\"f_[A-Za-z0-9_]+\"\n  \\],.*\n  \"isolation_matrix\": \\[\n    \\[\n      [01],")
# A passive RC network with losses to the outside is asymptotically stable: a physical check of the file.
fdi_cli_test(analyze_generated RC 0 CMD analyze ${_out}/generated.toml --json
  REQUIRES cli_generated_problem OUT_REGEX "\"order\": 12,.*\"stable\": true")
add_test(NAME cli_generate_problem_bad_size COMMAND ${CMAKE_COMMAND} ${_gen}|--faults|12|--actuators|4|--disturbances|8|-o|${_out}/generated_bad.toml
  -DRC=2 -DOUTPUTS=${_out}/generated_bad.toml -DERR_LINES=1 "-DERR_REGEX=--faults: 12 faults with 4 actuators leave 8 sensors" -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(cli_generate_problem_bad_size PROPERTIES LABELS cli)

# fdi design --method parity.
include(${CMAKE_CURRENT_SOURCE_DIR}/parity_design.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/kalman_design.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/statistical_evaluation.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/glr_signature.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/whitening.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/dc_motor_parity.cmake)
# fdi replay of a design with residual generators and an "arr" section (issue 8).
include(${CMAKE_CURRENT_SOURCE_DIR}/combined_replay.cmake)
# Hostile outputs (inputs, special files, symlinks, several outputs) and non-finite results (issue 18).
include(${CMAKE_CURRENT_SOURCE_DIR}/hostile.cmake)
# Hostile inputs: the readers' limits, numbers checked where read, the generated C (issue 18).
include(${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs.cmake)
# Bounded MSO enumeration work, --max-mso-work (issue 18 item 5).
include(${CMAKE_CURRENT_SOURCE_DIR}/hostile_mso_work.cmake)
# fdi performance (issue 15).
include(${CMAKE_CURRENT_SOURCE_DIR}/performance.cmake)
# fdi plot --sigma: singular values of the generators' internal forms and of the plant's groups.
include(${CMAKE_CURRENT_SOURCE_DIR}/sigma_plot.cmake)
# fdi design --method approximate (issue 15).
include(${CMAKE_CURRENT_SOURCE_DIR}/design_approximate.cmake)
# fdi design --method model-matching (issue 15 item 4).
include(${CMAKE_CURRENT_SOURCE_DIR}/model_matching.cmake)
# fdi select --method approximate (issue 15 item 5).
include(${CMAKE_CURRENT_SOURCE_DIR}/select_approximate.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/select_robust_lmi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/approximate_acceptance.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/robust_lmi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/hminus_hinf.cmake)
# fdi sdp (issue 16).
include(${CMAKE_CURRENT_SOURCE_DIR}/sdp.cmake)
# Shards and MPI ranks of select, thresholds and evaluate (issue 21).
include(${CMAKE_CURRENT_SOURCE_DIR}/batch.cmake)

# ---- the vehicle recipe of scripts/demo.sh: issue 6's test case and 100 independent fault-free runs
add_test(NAME cli_vehicle_recipe
  COMMAND ${CMAKE_COMMAND} -DFDI=$<TARGET_FILE:fdi> -DDESIGNS=${_designs}/vehicle -DOUT=${_out} -DFREE_RUNS=100
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_recipe.cmake)
set_tests_properties(cli_vehicle_recipe PROPERTIES LABELS cli)
# fdi pipeline: the vehicle with derived defaults only, and its bad inputs (issue 23).
include(${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cmake)

# ---- transfer-function models (CONTRACTS.md section 9; data/transfer/README.md) ----------------
set(_tf ${_data}/transfer)
fdi_cli_test(transfer_analyze RC 0 CMD analyze ${_tf}/varga_ex5_4_tf.toml
  OUT_REGEX "realized exactly with 5 states, minimal realization of order 3.*poles      3, 2, -2.*realization \\(minimal\\)")
fdi_cli_test(transfer_analyze_improper RC 0 CMD analyze ${_tf}/derivative.toml --json
  OUT_REGEX "\"h2\": {\n *\"u\": null.*\"hinf\": {\n *\"u\": null.*\"hinf_reason\": {\n *\"u\": \"improper: a pole at infinity\".*\"exact_order\": 2")
fdi_cli_test(transfer_analyze_improper_text RC 0 CMD analyze ${_tf}/derivative.toml
  OUT_REGEX "H-inf u: inf \\(improper: a pole at infinity\\)")
fdi_cli_test(transfer_analyze_discrete RC 0 CMD analyze ${_tf}/discrete_tf.toml --json
  OUT_REGEX "\"order\": 1,.*\"poles\": \\[\n *\\[\n *0.5,")
fdi_cli_test(transfer_bad_entry RC 2 CMD analyze ${_tf}/bad_entry.toml ERR_LINES 1
  ERR_REGEX "bad_entry.toml: transfer.u\\[1\\]\\[1\\]: \"sqrt\\(s\\)/\\(s\\+1\\)\": the variable inside sqrt at the nominal parameter values \\(line 7\\)")
if(Python3_Interpreter_FOUND)
  foreach(_ex 5_4 5_2)
    add_test(NAME cli_transfer_signatures_ex${_ex}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_signatures.py $<TARGET_FILE:fdi>
              ${_tf}/reference.json varga_ex${_ex} ${_tf}/varga_ex${_ex}_tf.toml ${_tf}/varga_ex${_ex}_ss.toml)
    set_tests_properties(cli_transfer_signatures_ex${_ex} PROPERTIES LABELS cli)
  endforeach()
  # A discrete case (entries in z) and an improper case, each against its state-space twin.
  add_test(NAME cli_transfer_signatures_discrete
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_signatures.py $<TARGET_FILE:fdi>
            ${_tf}/reference.json discrete_ex ${_tf}/discrete_ex_tf.toml ${_tf}/discrete_ex_ss.toml)
  add_test(NAME cli_transfer_signatures_improper_twins
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_signatures.py $<TARGET_FILE:fdi>
            ${_tf}/reference.json improper_descriptor ${_tf}/improper_tf.toml
            ${CMAKE_CURRENT_SOURCE_DIR}/data/improper_descriptor.toml)
  set_tests_properties(cli_transfer_signatures_discrete cli_transfer_signatures_improper_twins PROPERTIES LABELS cli)
endif()
# The realization against the entries, evaluated independently (NumPy of /usr/bin/python3).
if(EXISTS /usr/bin/python3)
  foreach(_m varga_ex5_4_tf varga_ex5_2_tf derivative discrete_tf discrete_ex_tf improper_tf zuniga_henrion)
    add_test(NAME cli_transfer_realization_${_m}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_realization.py $<TARGET_FILE:fdi> ${_tf}/${_m}.toml 1e-12)
    set_tests_properties(cli_transfer_realization_${_m} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  endforeach()
endif()
# fdi design --json: the efdsyn / fdichkspec information; --rdim (issue 17 item 3).
include(${CMAKE_CURRENT_SOURCE_DIR}/design_fdichkspec.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/design_status.cmake)
# Improper plants through signatures, design and select (issue 17 item 2; these tests asserted the
# refusal before): the Zuniga-Henrion disturbance group with a sensor fault on each output (degrees
# [1, 2, 3] of the all-faults signature), and an improper descriptor model written with [matrices].
fdi_cli_test(transfer_signatures_improper RC 0 CMD signatures ${_tf}/zuniga_henrion.toml --json
  OUT_REGEX "\"degrees\": \\[\n *\\[\n *1,\n *2,\n *3\n *\\]")
fdi_cli_test(transfer_design_improper RC 0 CMD design ${_tf}/zuniga_henrion.toml -o ${_out}/transfer_design_improper.json
  OUT_REGEX "r1    3      11111")
fdi_cli_test(descriptor_design_improper RC 0 CMD design ${_data}/improper_descriptor.toml -o ${_out}/descriptor_design_improper.json
  OUT_REGEX "r1    1      11 ")
fdi_cli_test(transfer_select_improper RC 0 CMD select ${_tf}/zuniga_henrion.toml -o ${_out}/transfer_select_improper.json
  --keep-dc-blind OUT_REGEX "14 candidates.*robust selection")
# Without --keep-dc-blind every candidate is blind at DC to f1 or f3 (G(0) zeroes the first entry of
# every null vector): the failure says so, names the model file and the option.
fdi_cli_test(transfer_select_improper_all_dc_blind RC 1 CMD select ${_tf}/zuniga_henrion.toml
  -o ${_out}/transfer_select_improper_blind.json ERR_LINES 1
  ERR_REGEX "zuniga_henrion.toml: no candidate could be designed and ranked: 14 candidates are blind at DC to a fault of the signature \\(--keep-dc-blind ranks them\\)")
fdi_cli_test(descriptor_select_improper RC 0 CMD select ${_data}/improper_descriptor.toml -o ${_out}/descriptor_select_improper.json
  OUT_REGEX "robust selection \\(\\*\\): 2 generators, orders 1 1")
# The designs checked without the toolbox (NumPy): Q [Gu Gd; I 0] = 0 at sampled points, stable,
# order = least order = the block Toeplitz degree of each fault (the polynomial model), and the
# signatures' degrees against DescriptorSystems.jl's glnull values (reference.json).
if(EXISTS /usr/bin/python3)
  add_test(NAME cli_improper_zuniga_henrion_designs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_improper.py $<TARGET_FILE:fdi> ${_tf}/zuniga_henrion.toml
            ${_out} ${_tf}/reference.json zuniga_henrion_glnull)
  add_test(NAME cli_improper_descriptor_designs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_improper.py $<TARGET_FILE:fdi> ${_data}/improper_descriptor.toml ${_out})
  set_tests_properties(cli_improper_zuniga_henrion_designs cli_improper_descriptor_designs PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
fdi_cli_test(transfer_arr_needs_matrices RC 2 CMD arr ${_tf}/varga_ex5_4_tf.toml ERR_LINES 1
  ERR_REGEX "varga_ex5_4_tf.toml: transfer: a transfer-function model has no state-space matrices")
# fdi design --minimal-bank: the global minimal realization of a bank (issue 17 item 3).
include(${CMAKE_CURRENT_SOURCE_DIR}/minimal_bank.cmake)
