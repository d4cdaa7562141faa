# Runtime tests: loader, evaluator, decision, C ABI, generated C source, soak; the no-allocation
# test is its own executable (it replaces the global allocation functions); the C example runs.
set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_data ${_dir}/data)

# A design turned into C source at build time, compiled into the test (c_source_test.cpp).
set(_gen_c ${CMAKE_CURRENT_BINARY_DIR}/three_sensors_design.c)
add_custom_command(OUTPUT ${_gen_c}
  COMMAND fdi_runtime_cgen ${_data}/three_sensors.json three_sensors_design ${_gen_c}
  DEPENDS fdi_runtime_cgen ${_data}/three_sensors.json
  COMMENT "Generating C source of three_sensors.json")
# The statistical evaluations (chi2, cusum, glr; issue 19) likewise.
set(_stat_c ${CMAKE_CURRENT_BINARY_DIR}/statistical_design.c)
add_custom_command(OUTPUT ${_stat_c}
  COMMAND fdi_runtime_cgen ${_data}/statistical.json statistical_design ${_stat_c}
  DEPENDS fdi_runtime_cgen ${_data}/statistical.json
  COMMENT "Generating C source of statistical.json")
add_library(fdi_runtime_test_design STATIC ${_gen_c} ${_stat_c})
set_target_properties(fdi_runtime_test_design PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(fdi_runtime_test_design PUBLIC fdi::runtime)
fdi_set_warnings(fdi_runtime_test_design)

fdi_add_test(runtime_tests
  SOURCES ${_dir}/load_design_test.cpp ${_dir}/evaluator_test.cpp ${_dir}/decision_test.cpp
          ${_dir}/c_api_test.cpp ${_dir}/c_source_test.cpp ${_dir}/soak_test.cpp
          ${_dir}/paired_path_test.cpp ${_dir}/shared_realization_test.cpp
  LIBS fdi::runtime fdi_runtime_test_design
  LABELS unit)

fdi_add_test(runtime_no_alloc_test SOURCES ${_dir}/no_alloc_test.cpp LIBS fdi::runtime LABELS unit)

# Parameter-estimation diagnosis in the runtime (estimator.h): loader, estimators, decision; and its
# own no-allocation test (it replaces the global allocation functions too).
fdi_add_test(runtime_estimator_tests SOURCES ${_dir}/estimator_test.cpp LIBS fdi::runtime LABELS unit)
fdi_add_test(runtime_estimator_no_alloc_test SOURCES ${_dir}/estimator_no_alloc_test.cpp LIBS fdi::runtime LABELS unit)
# ARR units (arr_unit.h, fdi_arr_*): no allocation in step/reset (the ARR-vs-engine equality test
# is tests/unit/arr/arr_runtime_test.cpp).
fdi_add_test(runtime_arr_no_alloc_test SOURCES ${_dir}/arr_no_alloc_test.cpp LIBS fdi::runtime LABELS unit)

# The C example over a log: the expected events, and the rejections of bad logs (the message;
# the exit status is 2).
add_test(NAME runtime_c_example
  COMMAND fdi_runtime_example ${_data}/three_sensors.json ${_data}/three_sensors_log.csv
          ${CMAKE_CURRENT_BINARY_DIR}/three_sensors_out.csv)
set_tests_properties(runtime_c_example PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^1 detected\n1\\.03 isolated f1\n1\\.59 cleared\nsamples=301 missing=2 detected=1\n$")
add_test(NAME runtime_c_example_missing_column
  COMMAND fdi_runtime_example ${_data}/three_sensors.json ${_data}/three_sensors_no_y2.csv)
set_tests_properties(runtime_c_example_missing_column PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "three_sensors_no_y2.csv: line 1: missing column \"y2\" that the design reads")
add_test(NAME runtime_c_example_truncated_log
  COMMAND fdi_runtime_example ${_data}/three_sensors.json ${_data}/three_sensors_truncated.csv)
set_tests_properties(runtime_c_example_truncated_log PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "three_sensors_truncated.csv: line 202: 2 fields, the header has 4")

# The JSON Schema accepts the test designs (generators and observers; the ARR sections fdi arr
# --export wrote for the wheel drive and the winding) and rejects broken ones (skipped without
# jsonschema: python3-jsonschema is in scripts/install_deps.sh).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME runtime_design_schema
    COMMAND ${Python3_EXECUTABLE} ${_dir}/check_schema.py ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json
            ${_data}/three_sensors.json ${_data}/statistical.json ${_data}/wheel_drive_arr.json ${_data}/winding_arr.json
            ${_data}/wheel_drive_arr_interval.json ${_data}/nonaffine_arr.json)
  set_tests_properties(runtime_design_schema PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()

# The "arr" sections as generated C source (fdi_runtime_cgen at build time, compiled as C99): the
# description equals the JSON-loaded section and its unit is bit for bit the JSON one's
# (wheel_drive_arr_interval.json: relation r2 with an "interval" bound, made for the tests;
# nonaffine_arr.json: the engine's export of a relation with an interval bound, arr_no_alloc_test.cpp).
set(_arr_gen_c)
foreach(_arr wheel_drive_arr winding_arr wheel_drive_arr_interval nonaffine_arr)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${_arr}_design.c
    COMMAND fdi_runtime_cgen ${_data}/${_arr}.json ${_arr} ${CMAKE_CURRENT_BINARY_DIR}/${_arr}_design.c
    DEPENDS fdi_runtime_cgen ${_data}/${_arr}.json
    COMMENT "Generating C source of ${_arr}.json")
  list(APPEND _arr_gen_c ${CMAKE_CURRENT_BINARY_DIR}/${_arr}_design.c)
endforeach()
add_library(fdi_runtime_test_arr_designs STATIC ${_arr_gen_c})
set_target_properties(fdi_runtime_test_arr_designs PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(fdi_runtime_test_arr_designs PUBLIC fdi::runtime)
fdi_set_warnings(fdi_runtime_test_arr_designs)
fdi_add_test(runtime_arr_c_source_test SOURCES ${_dir}/arr_c_source_test.cpp
  LIBS fdi::runtime fdi_runtime_test_arr_designs LABELS unit)
# The combined runner (runner.h): generators and an "arr" section on one sample, as each alone.
fdi_add_test(runtime_runner_test SOURCES ${_dir}/runner_test.cpp LIBS fdi::runtime LABELS unit)
fdi_add_test(runtime_runner_no_alloc_test SOURCES ${_dir}/runner_no_alloc_test.cpp LIBS fdi::runtime LABELS unit)
