# Hostile outputs (issue 18 item 2, fdi/core/atomic_file.h): each case of hostile_outputs.py in a
# scratch directory of its own; no signal, the stated exit status, one line naming the file,
# inputs and special files untouched, no temporary file left.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(_case export_c_over_its_design thresholds_in_place input_by_other_names device_node fifo directory
                symlink_written_through stdout_dash estimate_two_outputs_one_bad arr_plot_export_one_bad)
    set(_work ${_out}/hostile/${_case})
    add_test(NAME cli_hostile_outputs_${_case}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_outputs.py $<TARGET_FILE:fdi> ${_data}
              ${_designs} ${_work} ${_case})
    set_tests_properties(cli_hostile_outputs_${_case} PROPERTIES LABELS cli TIMEOUT 60)
  endforeach()
endif()

# Non-finite results are numerical failures (exit 1 naming the cause), never rows of inf.
fdi_cli_test(simulate_unstable_plant RC 1
  CMD simulate ${_data}/unstable_plant.toml --scenario ${_data}/scenario.toml -o ${_out}/unstable.csv
  OUTPUTS ${_out}/unstable.csv
  ERR_REGEX "numerical failure: simulate: the plant is unstable and the simulation overflowed at t = 3\\.[0-9]+ s \\(pole with Re = 2[0-9][0-9]\\.[0-9]+\\)"
  ERR_LINES 1)
# A residual that overflows in a fault-free log: the log, the row, the time and the cause, exit 1
# (was "design: generators[2].threshold: must be finite", exit 2).
fdi_cli_test(thresholds_overflowing_residual RC 1
  CMD thresholds ${_data}/design.json --logs ${_data}/log_overflow.csv --ts 0.01 -o ${_out}/x_overflow.json
  OUTPUTS ${_out}/x_overflow.json
  ERR_REGEX "log_overflow.csv: decision row r1: the largest fault-free value, [0-9.e+]+ at t = 0\\.[0-9]+ s, times the margin 1\\.2 overflows double precision"
  ERR_LINES 1)
# More Monte Carlo runs than the documented limit (kMaxMonteCarloRuns): exit 2 before any run (was "out of memory").
fdi_cli_test(thresholds_runs_beyond_limit RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 100000000000
      -o ${_out}/x_runs.json
  OUTPUTS ${_out}/x_runs.json ERR_REGEX "--runs: at most 1000000 Monte Carlo runs" ERR_LINES 1)
