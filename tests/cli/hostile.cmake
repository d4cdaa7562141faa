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
