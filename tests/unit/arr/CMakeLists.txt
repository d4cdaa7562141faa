file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(arr_tests SOURCES ${_src} LIBS fdi::arr fdi::synthesis LABELS unit)
target_compile_definitions(arr_tests PRIVATE FDI_ARR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# fdi arr / fdi rfsm end to end (the runner of tests/cli): JSON keys of CONTRACTS.md section 7,
# bad input -> status 2, one line, no output file.
if(COMMAND fdi_cli_test AND TARGET fdi AND TARGET fdi::arr)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
  file(MAKE_DIRECTORY ${_out})
  set(_wd ${PROJECT_SOURCE_DIR}/designs/wheel_drive)
  fdi_cli_test(arr_log RC 0 CMD simulate ${_wd}/model.toml --scenario ${_wd}/scenario.toml -o ${_out}/wd.csv
    OUTPUTS ${_out}/wd.csv SETUP cli_arr_log)
  fdi_cli_test(arr_json RC 0 CMD arr ${_wd}/model.toml ${_out}/wd.csv --json -o ${_out}/wd_arr.csv
    OUTPUTS ${_out}/wd_arr.csv
    OUT_REGEX "\"events\": .\n *{\n *\"faults\": \\[\n *\"f_U\",\n *\"Re\",\n *\"Le\"\n *\\],\n *\"kind\": \"detected\",\n *\"pattern\": \"10\",\n *\"time\": 6\\.0.*\"min_detectable\": {\n *\"f_U\": 0\\.[0-9]+,.*\"residuals\": \\[\n *\"r1\",\n *\"r2\"\n *\\]"
    FILE_REGEX ${_out}/wd_arr.csv "^time,r1,r2,a_r1,a_r2,alarm_r1,alarm_r2,mdf_f_U,mdf_f_i,mdf_f_omega_e,mdf_f_omega_s\n"
    REQUIRES cli_arr_log)
  fdi_cli_test(arr_plot RC 0 CMD arr ${_wd}/model.toml ${_out}/wd.csv --plot ${_out}/wd_arr.svg
    OUTPUTS ${_out}/wd_arr.svg OUT_REGEX "wrote .*wd_arr.svg" FILE_REGEX ${_out}/wd_arr.svg "<svg.*J_r1.*threshold"
    REQUIRES cli_arr_log)
  fdi_cli_test(arr_no_column RC 2 CMD arr ${_wd}/model.toml ${_out}/wd.csv --known phi -o ${_out}/wd_arr_bad.csv
    OUTPUTS ${_out}/wd_arr_bad.csv ERR_REGEX "wd.csv: phi: no such column" ERR_LINES 1 REQUIRES cli_arr_log)
  fdi_cli_test(arr_wrong_log RC 2 CMD arr ${PROJECT_SOURCE_DIR}/designs/winding/model.toml ${_out}/wd.csv
    ERR_REGEX "wd.csv: time: sample time 0.001000 s differs from the discrete model" ERR_LINES 1 REQUIRES cli_arr_log)
  fdi_cli_test(arr_bad_order RC 2 CMD arr ${_wd}/model.toml ${_out}/wd.csv --order 7 ERR_LINES 1 REQUIRES cli_arr_log)
  fdi_cli_test(rfsm_json RC 0 CMD rfsm ${_wd}/model.toml --json
    OUT_REGEX "\"residuals\": \\[\n *\"r1\",\n *\"r2\"\n *\\],\n *\"rows\": \\[\n *{\n *\"detectable\": true,\n *\"isolable\": false,\n *\"kind\": \"fault\",\n *\"name\": \"f_U\"")
  fdi_cli_test(rfsm_log RC 0 CMD rfsm ${_wd}/model.toml --log ${_out}/wd.csv OUT_REGEX "Js_dN \\(p\\) +0 +0 +0 +0" REQUIRES cli_arr_log)
endif()
