# fdi replay of a design with residual generators AND an "arr" section (issue 8): the wheel drive's
# generator design (fdi design --ts 0.001, thresholds from 4 fault-free runs) and the "arr" section
# fdi arr --export wrote for the same model, assembled into one document (assemble_design.cmake).
# One replay of it equals the replays of its two parts alone (compare_combined_replay.py: events,
# JSON keys, -o columns), the document validates against the schema, export-c writes both
# accessors, and --resample is refused for it. A document whose "arr" section was exported at
# another sample time than the generators (--ts 0.01 vs 0.001) is refused before anything runs. (Included by tests/cli/CMakeLists.txt.)
set(_wd ${_designs}/wheel_drive)
set(_c ${_out}/combined)
file(MAKE_DIRECTORY ${_c})
fdi_cli_test(combined_log RC 0 CMD simulate ${_wd}/model.toml --scenario ${_wd}/scenario.toml -o ${_c}/wd.csv
  OUTPUTS ${_c}/wd.csv SETUP cli_combined_log)
fdi_cli_test(combined_gen_design RC 0 CMD design ${_wd}/model.toml --ts 0.001 -o ${_c}/gen0.json
  OUTPUTS ${_c}/gen0.json SETUP cli_combined_gen0)
fdi_cli_test(combined_gen_thresholds RC 0
  CMD thresholds ${_c}/gen0.json ${_wd}/model.toml --scenario ${_wd}/scenario.toml --runs 4 -o ${_c}/gen.json
  OUTPUTS ${_c}/gen.json REQUIRES cli_combined_gen0 SETUP cli_combined_gen)
fdi_cli_test(combined_arr_export RC 0 CMD arr ${_wd}/model.toml --export ${_c}/arr.json --ts 0.001
  OUTPUTS ${_c}/arr.json SETUP cli_combined_arr)
# assemble(<test name> <arr part> <document> <fixture of the arr part> <fixture set up>)
function(assemble name arr out arr_fixture setup)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DGEN=${_c}/gen.json -DARR=${arr} -DOUT=${out} -P ${CMAKE_CURRENT_SOURCE_DIR}/assemble_design.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli FIXTURES_REQUIRED "cli_combined_gen;${arr_fixture}" FIXTURES_SETUP ${setup})
endfunction()
assemble(cli_combined_assemble ${_c}/arr.json ${_c}/both.json cli_combined_arr cli_combined_both)
# The three replays (JSON on stdout, kept by the comparison below through files).
foreach(_part both gen arr)
  add_test(NAME cli_combined_replay_${_part}
    COMMAND ${CMAKE_COMMAND} -DFDI=$<TARGET_FILE:fdi> -DDESIGN=${_c}/${_part}.json -DLOG=${_c}/wd.csv
            -DJSON=${_c}/replay_${_part}.json -DCSV=${_c}/replay_${_part}.csv
            -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_to_files.cmake)
  set_tests_properties(cli_combined_replay_${_part} PROPERTIES LABELS cli
                       FIXTURES_REQUIRED "cli_combined_both;cli_combined_log" FIXTURES_SETUP cli_combined_replays)
endforeach()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_combined_replay_equals_parts
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_combined_replay.py
            ${_c}/replay_both.json ${_c}/replay_both.csv ${_c}/replay_gen.json ${_c}/replay_gen.csv
            ${_c}/replay_arr.json ${_c}/replay_arr.csv)
  set_tests_properties(cli_combined_replay_equals_parts PROPERTIES LABELS cli FIXTURES_REQUIRED cli_combined_replays)
  add_test(NAME cli_combined_design_schema
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/runtime/check_schema.py
            ${PROJECT_SOURCE_DIR}/docs/fdi-design-1.schema.json ${_c}/both.json ${_c}/arr.json)
  set_tests_properties(cli_combined_design_schema PROPERTIES LABELS cli SKIP_RETURN_CODE 77 FIXTURES_REQUIRED cli_combined_both)
endif()
fdi_cli_test(combined_replay_text RC 0 CMD replay ${_c}/both.json ${_c}/wd.csv
  OUT_REGEX "and 2 analytical redundancy relations\n.*6\\.0410  \\[arr\\] +detected +f_U, Re, Le\n +6\\.3110  \\[generators\\] detected"
  REQUIRES "cli_combined_both;cli_combined_log")
fdi_cli_test(combined_replay_resample RC 2 CMD replay ${_c}/both.json ${_c}/wd.csv --resample -o ${_c}/x.csv
  OUTPUTS ${_c}/x.csv ERR_REGEX "--resample: not for a design with an \"arr\" section" ERR_LINES 1
  REQUIRES "cli_combined_both;cli_combined_log")
fdi_cli_test(combined_export_c RC 0 CMD export-c ${_c}/both.json -o ${_c}/both.c --symbol wd
  OUTPUTS ${_c}/both.c OUT_REGEX "const fdi_design_desc\\* wd\\(void\\), const fdi_arr_desc\\* wd_arr\\(void\\)"
  FILE_REGEX ${_c}/both.c "wd_generators\\[\\] = .*wd_arr_relations\\[\\] = .*const fdi_arr_desc\\* wd_arr\\(void\\) { return &wd_arr_desc; }"
  REQUIRES cli_combined_both)
fdi_cli_test(combined_export_c_arr_only RC 0 CMD export-c ${_c}/arr.json -o ${_c}/arr.c --symbol wd
  OUTPUTS ${_c}/arr.c OUT_REGEX "wrote .*arr.c: const fdi_arr_desc\\* wd_arr\\(void\\)\n$" REQUIRES cli_combined_arr)
fdi_cli_test(combined_arr_export_ts RC 0 CMD arr ${_wd}/model.toml --export ${_c}/arr_ts.json --ts 0.01
  OUTPUTS ${_c}/arr_ts.json SETUP cli_combined_arr_ts)
assemble(cli_combined_assemble_ts ${_c}/arr_ts.json ${_c}/mixed_ts.json cli_combined_arr_ts cli_combined_mixed_ts)
set(_ts_message "arr\\.sample_time: 0\\.01 s differs from sample_time 0\\.001 s of the residual generators")
fdi_cli_test(combined_replay_sample_time RC 2 CMD replay ${_c}/mixed_ts.json ${_c}/wd.csv -o ${_c}/x_ts.csv
  OUTPUTS ${_c}/x_ts.csv ERR_REGEX "${_ts_message}" ERR_LINES 1 REQUIRES "cli_combined_mixed_ts;cli_combined_log")
fdi_cli_test(combined_export_c_sample_time RC 2 CMD export-c ${_c}/mixed_ts.json -o ${_c}/x_ts.c
  OUTPUTS ${_c}/x_ts.c ERR_REGEX "${_ts_message}" ERR_LINES 1 REQUIRES cli_combined_mixed_ts)
fdi_cli_test(combined_export_c_bad_symbol RC 2 CMD export-c ${_c}/both.json -o ${_c}/x_symbol.c --symbol 1x
  OUTPUTS ${_c}/x_symbol.c ERR_REGEX "^fdi: symbol: \"1x\" is not a C identifier\n$" ERR_LINES 1 REQUIRES cli_combined_both)
fdi_cli_test(combined_arr_boxes RC 0 CMD arr ${_wd}/model.toml --export ${_c}/boxes.json --ts 0.001 --boxes 8
  OUTPUTS ${_c}/boxes.json)
foreach(_boxes 0 -3 1048577)
  fdi_cli_test(combined_arr_boxes_${_boxes} RC 2 CMD arr ${_wd}/model.toml --export ${_c}/x_boxes.json --ts 0.001 --boxes ${_boxes}
    OUTPUTS ${_c}/x_boxes.json ERR_REGEX "--boxes: expected 1 \\.\\. 2\\^20 \\(1048576\\), found ${_boxes}" ERR_LINES 1)
endforeach()
