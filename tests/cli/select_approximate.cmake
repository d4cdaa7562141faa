# fdi select --method approximate (included by tests/cli/CMakeLists.txt; issue 15 item 5, CONTRACTS.md
# section 10): candidates are approximate fault detection filters (Varga 2017, Procedure AFD) ranked
# by gap, then gamma. check_select_approximate.py certifies the written generators against the plant
# evaluated by NumPy (decoupling, Rw co-inner, |Rf_j|^2 equal to the bound gf^H (gw gw^H)^-1 gf of the
# pointwise nullspace, the ranking) and runs fdi performance, thresholds, simulate, replay and export-c
# on the file: the wheel drive (w: its three measurement errors) and the vehicle with sensor noise
# (data/vehicle_noise.toml). The shards merged give the selection of one run; bad input.
if(EXISTS /usr/bin/python3)
  add_test(NAME cli_select_approx_wheel_chain
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_select_approximate.py $<TARGET_FILE:fdi>
            ${_designs}/wheel_drive/model.toml ${_designs}/wheel_drive/scenario.toml ${_out} select_approx_wheel)
  add_test(NAME cli_select_approx_vehicle_chain
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_select_approximate.py $<TARGET_FILE:fdi>
            ${_data}/vehicle_noise.toml ${_designs}/vehicle/scenario.toml ${_out} select_approx_vehicle)
  set_tests_properties(cli_select_approx_wheel_chain cli_select_approx_vehicle_chain PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
set(_wd ${_designs}/wheel_drive/model.toml)
fdi_cli_test(select_approx_wheel RC 0 CMD select ${_wd} --method approximate -o ${_out}/select_approx_w.json
  OUTPUTS ${_out}/select_approx_w.json
  OUT_REGEX "ranked by gap = beta / gamma_w.*gap selection \\(\\*\\): 2 generators, orders 3 1.*r1 +3 +3 +1 +0\\.542076 +1 +0\\.542076 +0\\.542076 .* solved\n +r2 +2 +1 +1 +0\\.0495602 +1 +0\\.0495602 +0\\.0495602 .* solved\n"
  FILE_REGEX ${_out}/select_approx_w.json "\"approximate\": {\"basis_rows\": 1, \"kind\": \"standard\", \"rdim\": 1, \"status\": \"solved\"}.*\"gap\": 0\\.5420761175[0-9]*.*\"rank\": \"gap\"")
fdi_cli_test(select_approx_shard1 RC 0 CMD select ${_wd} --method approximate --shard 1/2 -o ${_out}/select_approx_p1.json
  OUTPUTS ${_out}/select_approx_p1.json SETUP cli_select_approx_p1)
fdi_cli_test(select_approx_shard2 RC 0 CMD select ${_wd} --method approximate --shard 2/2 -o ${_out}/select_approx_p2.json
  OUTPUTS ${_out}/select_approx_p2.json SETUP cli_select_approx_p2)
fdi_cli_test(select_approx_merge RC 0
  CMD merge ${_out}/select_approx_p1.json ${_out}/select_approx_p2.json -o ${_out}/select_approx_m.json --json
  OUTPUTS ${_out}/select_approx_m.json
  OUT_REGEX "\"generators\": .\n +{\n +\"basis_rows\": 1,\n +\"beta\": 0\\.5420761175[0-9]*,\n +\"candidate\": 2,.*\"name\": \"r1\",.*\"candidate\": 1,.*\"name\": \"r2\",.*\"rank\": \"gap\""
  REQUIRES "cli_select_approx_p1;cli_select_approx_p2")
fdi_cli_test(select_approx_no_w RC 2 CMD select ${_designs}/vehicle/model.toml --method approximate -o ${_out}/select_approx_x.json
  OUTPUTS ${_out}/select_approx_x.json ERR_REGEX "vehicle/model.toml: inputs.w: the model has no noise inputs" ERR_LINES 1)
fdi_cli_test(select_approx_rank RC 2 CMD select ${_wd} --method approximate --rank margin -o ${_out}/select_approx_x.json
  OUTPUTS ${_out}/select_approx_x.json ERR_REGEX "--rank: not with --method approximate" ERR_LINES 1)
fdi_cli_test(select_approx_bad_method RC 2 CMD select ${_wd} --method parity -o ${_out}/select_approx_x.json
  OUTPUTS ${_out}/select_approx_x.json ERR_REGEX "--method: expected nullspace \\(default\\) or approximate, found 'parity'" ERR_LINES 1)
fdi_cli_test(select_approx_freq_exact RC 2 CMD select ${_wd} --freq 1 -o ${_out}/select_approx_x.json
  OUTPUTS ${_out}/select_approx_x.json ERR_REGEX "--freq: only with --method approximate" ERR_LINES 1)
