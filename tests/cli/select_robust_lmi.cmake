# fdi select --include robust-lmi (included by tests/cli/CMakeLists.txt; issue 22 item 5, CONTRACTS.md
# section 15): the robust LMI filters (all faults, then one per fault) as candidates beside the
# nullspace ones, ranked by the same gamma. check_select_robust_lmi.py: the nullspace rows unchanged
# against a run without the option, the robust rows' keys, gamma <= gamma_guaranteed, one ranking by
# ascending gamma; on the vehicle a robust filter is selected (the f_r filter, rank 1) and its gamma
# is recomputed by NumPy from the written file at its maximiser; the unstable plant's SDPs fail and
# the selection still runs, as on the wheel drive (every filter infeasible). Bad input: exit 2, one line, no output file.
if(EXISTS /usr/bin/python3)
  set(_srl ${CMAKE_CURRENT_SOURCE_DIR}/check_select_robust_lmi.py)
  add_test(NAME cli_select_robust_lmi_plant
    COMMAND /usr/bin/python3 ${_srl} $<TARGET_FILE:fdi> ${_data}/plant.toml ${_out} select_rl_plant)
  add_test(NAME cli_select_robust_lmi_vehicle_selected
    COMMAND /usr/bin/python3 ${_srl} $<TARGET_FILE:fdi> ${_designs}/vehicle/model.toml ${_out} select_rl_vehicle
            --selected --budget 40 --polish 0 --tune-budget 0)
  add_test(NAME cli_select_robust_lmi_sdp_fails
    COMMAND /usr/bin/python3 ${_srl} $<TARGET_FILE:fdi> ${_data}/select_robust_unstable.toml ${_out} select_rl_unstable)
  # The wheel drive: no common Lyapunov matrix of the plant over its 256 vertices, so all 5 filters are
  # infeasible; the selection is the one without the option.
  add_test(NAME cli_select_robust_lmi_wheel_drive
    COMMAND /usr/bin/python3 ${_srl} $<TARGET_FILE:fdi> ${_designs}/wheel_drive/model.toml ${_out} select_rl_wheel
            --budget 40 --polish 0 --tune-budget 0)
  set_tests_properties(cli_select_robust_lmi_plant cli_select_robust_lmi_vehicle_selected cli_select_robust_lmi_sdp_fails
                       cli_select_robust_lmi_wheel_drive PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
fdi_cli_test(select_robust_lmi_text RC 0 CMD select ${_data}/plant.toml --include robust-lmi -o ${_out}/select_rl_text.json
  OUTPUTS ${_out}/select_rl_text.json
  OUT_REGEX "4 candidates.*\\[robust-lmi, gamma_guaranteed 0\\.155[0-9]*\\].*robust-lmi: 3 filters over 2 vertices, SDP work [0-9.e+]+ each, [0-9.e+]+ in all \\(limit 1e\\+09\\).*{f1,f2}: candidate 4\n +{f1}: not a candidate \\(sdp_status solved\\): the filter for {f1} has the all-faults filter's signature: dropped, not a candidate\n +{f2}: not a candidate \\(sdp_status solved\\): the filter for {f2} has the all-faults filter's signature: dropped, not a candidate\n"
  FILE_REGEX ${_out}/select_rl_text.json "\"include\": \\[\"robust-lmi\"\\],.*\"robust_lmi\": {\n *\"filters\": \\[")
fdi_cli_test(select_robust_lmi_sdp_fails_stderr RC 0
  CMD select ${_data}/select_robust_unstable.toml --include robust-lmi -o ${_out}/select_rl_unstable_text.json
  OUTPUTS ${_out}/select_rl_unstable_text.json
  OUT_REGEX "{f1,f2}: not a candidate \\(sdp_status (failed|infeasible)\\).*robust selection \\(\\*\\): 2 generators"
  ERR_REGEX "fdi: select: robust-lmi filter {f1,f2} is not a candidate \\(sdp_status (failed|infeasible)\\)" ERR_LINES 3)
fdi_cli_test(select_robust_lmi_unknown RC 2 CMD select ${_data}/plant.toml --include robust-lmi,parity -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "--include: unknown value 'parity' \\(expected robust-lmi\\)" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_over_work RC 2 CMD select ${_data}/plant.toml --include robust-lmi --max-work 100 -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json
  ERR_REGEX "plant.toml: parameters: select --include robust-lmi \\(3 SDPs of work [0-9.]+ each\\): 2 vertices of the box coordinates \\(a\\) give an SDP of work [0-9.e+]+ .*above the limit 100" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_work_without_include RC 2 CMD select ${_data}/plant.toml --max-work 1e9 -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "--max-work: only with --include robust-lmi" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_work_bad RC 2 CMD select ${_data}/plant.toml --include robust-lmi --max-work -5 -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "--max-work: must be a finite number > 0" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_shard RC 2 CMD select ${_data}/plant.toml --include robust-lmi --shard 1/2 -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "--include robust-lmi: not with --shard or mpirun" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_approximate RC 2
  CMD select ${_designs}/wheel_drive/model.toml --include robust-lmi --method approximate -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "--include robust-lmi: not with --method approximate" ERR_LINES 1)
fdi_cli_test(select_robust_lmi_transfer RC 2
  CMD select ${_data}/transfer/varga_ex5_4_tf.toml --include robust-lmi -o ${_out}/select_rl_x.json
  OUTPUTS ${_out}/select_rl_x.json ERR_REGEX "varga_ex5_4_tf.toml: transfer: robust-lmi: needs a state-space model" ERR_LINES 1)
