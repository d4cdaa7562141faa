# Batch work beyond one machine (issue 21, CONTRACTS.md section 13): shards of a job array
# (--shard k/N + fdi merge) and MPI ranks (mpirun -np N, FDI_MPI) give the bytes of one run
# (batch_identity.py compares them); fdi merge refuses a missing or duplicated shard and a part
# computed with other options, naming the part; a bad input on some MPI ranks ends every rank
# with the single-process message and exit status, and no file.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  return()
endif()
set(_b ${_out}/batch)
set(_identity ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/batch_identity.py $<TARGET_FILE:fdi>)
set(_thr_args thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 40
    --false-alarm 0.01 --threads 2)
set(_eval_args ${_out}/vehicle_thr.json ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml
    --scenario ${_designs}/vehicle/scenario_faultfree.toml --runs 4 --grace 0.5 --threads 2)
set(_vsel_args select ${_designs}/vehicle/model.toml --budget 20 --grid 2 --polish 0 --tune-budget 0 --threads 2)

# ---- shards: N = 3 parts merged == one run -----------------------------------------------------------
add_test(NAME cli_batch_shards_thresholds COMMAND ${_identity} ${_b}/thr shards 3 design.json -- ${_thr_args})
set_tests_properties(cli_batch_shards_thresholds PROPERTIES LABELS cli FIXTURES_SETUP cli_batch_thr_parts)
add_test(NAME cli_batch_shards_evaluate COMMAND ${_identity} ${_b}/eval shards 3 report.json -- evaluate ${_eval_args} --json)
set_tests_properties(cli_batch_shards_evaluate PROPERTIES LABELS cli FIXTURES_REQUIRED cli_vehicle_thr
                     FIXTURES_SETUP cli_batch_eval_parts)
add_test(NAME cli_batch_shards_evaluate_text COMMAND ${_identity} ${_b}/eval_text shards 3 report.txt -- evaluate ${_eval_args})
set_tests_properties(cli_batch_shards_evaluate_text PROPERTIES LABELS cli FIXTURES_REQUIRED cli_vehicle_thr)
add_test(NAME cli_batch_shards_select COMMAND ${_identity} ${_b}/sel shards 3 design.json -- ${_vsel_args})
set_tests_properties(cli_batch_shards_select PROPERTIES LABELS cli)

# ---- fdi merge refuses what is not the one run ----------------------------------------------------------
set(_p ${_b}/thr/shards)
fdi_cli_test(batch_merge_missing_shard RC 2 CMD merge ${_p}/part_1.json ${_p}/part_3.json -o ${_b}/missing.json
  OUTPUTS ${_b}/missing.json ERR_REGEX "merge: shard 2/3 is missing.*part_1.json" ERR_LINES 1 REQUIRES cli_batch_thr_parts)
fdi_cli_test(batch_merge_duplicated_shard RC 2
  CMD merge ${_p}/part_1.json ${_p}/part_2.json ${_p}/part_2.json -o ${_b}/twice.json
  OUTPUTS ${_b}/twice.json ERR_REGEX "part_2.json: shard: shard 2/3 given twice" ERR_LINES 1 REQUIRES cli_batch_thr_parts)
fdi_cli_test(batch_other_options_part RC 0
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 40 --false-alarm 0.02
      --shard 2/3 -o ${_b}/other_part_2.json
  OUTPUTS ${_b}/other_part_2.json SETUP cli_batch_other_part)
fdi_cli_test(batch_merge_part_of_other_options RC 2
  CMD merge ${_p}/part_1.json ${_b}/other_part_2.json ${_p}/part_3.json -o ${_b}/other.json
  OUTPUTS ${_b}/other.json ERR_REGEX "other_part_2.json: command: computed with other options than .*part_1.json" ERR_LINES 1
  REQUIRES "cli_batch_thr_parts;cli_batch_other_part")
fdi_cli_test(batch_merge_thresholds_with_evaluate RC 2
  CMD merge ${_p}/part_1.json ${_b}/eval/shards/part_2.json ${_p}/part_3.json -o ${_b}/mixed.json
  OUTPUTS ${_b}/mixed.json ERR_REGEX "eval/shards/part_2.json: format: not fdi-thresholds-part/1" ERR_LINES 1
  REQUIRES "cli_batch_thr_parts;cli_batch_eval_parts")
# Hand-made parts: memory is sized from "items" and "shard" only once they are checked (a bound of
# 10^9 items, the total of the results lists, N at most the parts given).
set(_planted_head "\"format\": \"fdi-thresholds-part/1\", \"command\": [], \"inputs\": []")
file(WRITE ${_b}/planted/huge_items.json "{${_planted_head}, \"shard\": [1, 1], \"items\": 100000000000000, \"results\": []}\n")
file(WRITE ${_b}/planted/float_items.json "{${_planted_head}, \"shard\": [1, 1], \"items\": 1e14, \"results\": []}\n")
file(WRITE ${_b}/planted/short_items.json "{${_planted_head}, \"shard\": [1, 1], \"items\": 5, \"results\": []}\n")
file(WRITE ${_b}/planted/huge_shard.json "{${_planted_head}, \"shard\": [1, 2000000000], \"items\": 0, \"results\": []}\n")
file(WRITE ${_b}/planted/many_shards.json "{${_planted_head}, \"shard\": [1, 1000000], \"items\": 0, \"results\": []}\n")
fdi_cli_test(batch_merge_planted_huge_items RC 2 CMD merge ${_b}/planted/huge_items.json -o ${_b}/planted/out1.json
  OUTPUTS ${_b}/planted/out1.json ERR_REGEX "planted/huge_items.json: items: more than 1000000000 items" ERR_LINES 1)
fdi_cli_test(batch_merge_planted_float_items RC 2 CMD merge ${_b}/planted/float_items.json -o ${_b}/planted/out2.json
  OUTPUTS ${_b}/planted/out2.json ERR_REGEX "planted/float_items.json: items: must be a count" ERR_LINES 1)
fdi_cli_test(batch_merge_planted_short_items RC 2 CMD merge ${_b}/planted/short_items.json -o ${_b}/planted/out3.json
  OUTPUTS ${_b}/planted/out3.json ERR_REGEX "planted/short_items.json: items: 5 items, but the parts hold 0 results"
  ERR_LINES 1)
fdi_cli_test(batch_merge_planted_huge_shard RC 2 CMD merge ${_b}/planted/huge_shard.json -o ${_b}/planted/out4.json
  OUTPUTS ${_b}/planted/out4.json ERR_REGEX "planted/huge_shard.json: shard: N out of range" ERR_LINES 1)
fdi_cli_test(batch_merge_planted_many_shards RC 2 CMD merge ${_b}/planted/many_shards.json -o ${_b}/planted/out5.json
  OUTPUTS ${_b}/planted/out5.json ERR_REGEX "merge: shard 2/1000000 is missing.*planted/many_shards.json" ERR_LINES 1)
fdi_cli_test(batch_shard_with_logs RC 2
  CMD thresholds ${_data}/design.json --logs ${_data}/log_with_nan.csv --ts 0.01 --shard 1/2 -o ${_b}/logs_part.json
  OUTPUTS ${_b}/logs_part.json ERR_REGEX "--shard: only for Monte Carlo runs" ERR_LINES 1)
fdi_cli_test(batch_evaluate_shard_without_output RC 2
  CMD evaluate ${_eval_args} --shard 1/2
  ERR_REGEX "--shard: needs -o PART.json" ERR_LINES 1 REQUIRES cli_vehicle_thr)

# ---- the progress line: on a terminal, or with FDI_PROGRESS=1 (ctest's stderr is a pipe) -----------------
fdi_cli_test(batch_progress_forced RC 0 CMD ${_thr_args} -o ${_b}/progress.json
  OUTPUTS ${_b}/progress.json ERR_REGEX "fdi thresholds: runs 40/40, [0-9.e+]+/s, ETA 0 s")
set_tests_properties(cli_batch_progress_forced PROPERTIES ENVIRONMENT FDI_PROGRESS=1)
fdi_cli_test(batch_progress_silent_in_a_pipe RC 0 CMD ${_thr_args} -o ${_b}/progress2.json
  OUTPUTS ${_b}/progress2.json ERR_LINES 0)

# ---- MPI ranks (FDI_MPI): mpirun -np 3 == one run, on the vehicle and the generated 12-fault problem; a bad
# input planted on ranks 1, 2 ----------------------------------------------------------------------------
if(FDI_MPI)
  find_program(FDI_MPIEXEC NAMES mpirun mpiexec)
endif()
if(FDI_MPI AND FDI_MPIEXEC)
  add_test(NAME cli_batch_mpi_select COMMAND ${_identity} ${_b}/mpi_sel mpi 3 design.json -- ${_vsel_args})
  set_tests_properties(cli_batch_mpi_select PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC} LABELS "cli;mpi")
  add_test(NAME cli_batch_mpi_thresholds COMMAND ${_identity} ${_b}/mpi_thr mpi 3 design.json --
           thresholds ${_out}/vehicle_design.json ${_designs}/vehicle/model.toml
           --scenario ${_designs}/vehicle/scenario_faultfree.toml --runs 30 --margin 1.5 --false-alarm 0.01 --threads 2)
  set_tests_properties(cli_batch_mpi_thresholds PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC} LABELS "cli;mpi"
                       FIXTURES_REQUIRED cli_vehicle_design)
  add_test(NAME cli_batch_mpi_evaluate COMMAND ${_identity} ${_b}/mpi_eval mpi 3 report.json -- evaluate ${_eval_args} --json)
  set_tests_properties(cli_batch_mpi_evaluate PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC} LABELS "cli;mpi"
                       FIXTURES_REQUIRED cli_vehicle_thr)
  # The generated 12-fault problem (bench/selection/generate_problem.cpp, fixture of tests/cli/CMakeLists.txt).
  add_test(NAME cli_batch_mpi_select_generated COMMAND ${_identity} ${_b}/mpi_gen mpi 3 design.json --
           select ${_out}/generated.toml --budget 20 --polish 0 --grid 2 --tune-budget 0 --threads 1)
  set_tests_properties(cli_batch_mpi_select_generated PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC} LABELS "cli;mpi"
                       FIXTURES_REQUIRED cli_generated_problem)
  # thresholds and evaluate on it too (its fault-free scenario: tests/cli/data/generated_faultfree.toml)
  set(_gen_scen ${_out}/generated.toml --scenario ${_data}/generated_faultfree.toml)
  add_test(NAME cli_batch_mpi_thresholds_generated COMMAND ${_identity} ${_b}/mpi_gen_thr mpi 3 design.json --
           thresholds ${_out}/select_generated.json ${_gen_scen} --runs 20 --false-alarm 0.01 --threads 2)
  set_tests_properties(cli_batch_mpi_thresholds_generated PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC}
                       LABELS "cli;mpi" FIXTURES_REQUIRED "cli_generated_problem;cli_select_generated")
  fdi_cli_test(batch_generated_thr RC 0
    CMD thresholds ${_out}/select_generated.json ${_gen_scen} --runs 20 --false-alarm 0.01 -o ${_b}/generated_thr.json
    OUTPUTS ${_b}/generated_thr.json REQUIRES "cli_generated_problem;cli_select_generated" SETUP cli_batch_generated_thr)
  add_test(NAME cli_batch_mpi_evaluate_generated COMMAND ${_identity} ${_b}/mpi_gen_eval mpi 3 report.json --
           evaluate ${_b}/generated_thr.json ${_gen_scen} --runs 6 --threads 2 --json)
  set_tests_properties(cli_batch_mpi_evaluate_generated PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC}
                       LABELS "cli;mpi" FIXTURES_REQUIRED "cli_generated_problem;cli_batch_generated_thr")
  add_test(NAME cli_batch_mpi_planted_bad_input COMMAND ${_identity} ${_b}/mpi_bad mpi-bad 3 design.json --
           ${_thr_args} -- thresholds ${_data}/bad_design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 40)
  set_tests_properties(cli_batch_mpi_planted_bad_input PROPERTIES ENVIRONMENT FDI_MPIRUN=${FDI_MPIEXEC} LABELS "cli;mpi")
  # Open MPI does not free what MPI_Init allocates (its plugins, ompi_op_base_op_select): under
  # FDI_SANITIZE LeakSanitizer reports that at every rank's exit and fails all of these. The leak
  # check is off for the MPI ranks only; the address and undefined-behaviour checks stay on.
  if(FDI_SANITIZE)
    set_property(TEST cli_batch_mpi_select cli_batch_mpi_thresholds cli_batch_mpi_evaluate
                 cli_batch_mpi_select_generated cli_batch_mpi_thresholds_generated
                 cli_batch_mpi_evaluate_generated cli_batch_mpi_planted_bad_input
                 APPEND PROPERTY ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
  endif()
endif()
