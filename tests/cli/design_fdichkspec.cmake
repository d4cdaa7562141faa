# fdi design: the efdsyn / fdichkspec information (CONTRACTS.md section 9, issue 17 items 3-4).
# --json reports per generator rdim, nullspace_dim, basis_order, least_order, degrees and, parallel to
# generators, rdims / orders / least_orders / degrees as fdi signatures --json; checked against the
# published values of FaultDetectionTools.jl / Varga 2017 (data/transfer/reference.json) on both forms of
# Examples 5.4 and 5.2. --rdim k: k residual outputs, certified by the normal rank of Q computed by NumPy
# (check_design_fdichkspec.py), k above the nullspace dimension refused (exit 2), and a k = 2 design taken
# through fdi thresholds and fdi replay.
if(EXISTS /usr/bin/python3)
  foreach(_ex 5_4 5_2)
    add_test(NAME cli_design_fdichkspec_ex${_ex}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_design_fdichkspec.py reference $<TARGET_FILE:fdi>
              ${_tf}/reference.json varga_ex${_ex} ${_out} ${_tf}/varga_ex${_ex}_tf.toml ${_tf}/varga_ex${_ex}_ss.toml)
    set_tests_properties(cli_design_fdichkspec_ex${_ex} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  endforeach()
  add_test(NAME cli_design_rdim_exact_vehicle
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_design_fdichkspec.py rdim $<TARGET_FILE:fdi>
            ${_designs}/vehicle/model.toml ${_out})
  set_tests_properties(cli_design_rdim_exact_vehicle PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
fdi_cli_test(design_json_basis_vehicle RC 0 CMD design ${_designs}/vehicle/model.toml --json -o ${_out}/fdichk_vehicle.json
  OUTPUTS ${_out}/fdichk_vehicle.json
  OUT_REGEX "\"basis_order\": 2,\n *\"decoupling_residual\".*\"degrees\": \\[\n *0,\n *0,\n *1,\n *1\n *\\],.*\"least_order\": 0,.*\"nullspace_dim\": 4,.*\"order\": 0,\n *\"rdim\": 1,.*\"least_orders\": \\[\n *0\n *\\],.*\"orders\": \\[\n *2\n *\\],.*\"rdims\": \\[\n *4\n *\\]")
fdi_cli_test(design_rdim_bank_row_over RC 2
  CMD design ${_data}/plant.toml --spec ${_data}/plant_bank_spec.json --rdim 2 -o ${_out}/fdichk_bank.json
  OUTPUTS ${_out}/fdichk_bank.json ERR_LINES 1
  ERR_REGEX "plant.toml: --rdim: 2 exceeds the dimension 1 of the left nullspace of row 2 \\(at most 1 residual outputs\\)")
fdi_cli_test(design_rdim_negative RC 2 CMD design ${_data}/plant.toml --rdim -1 -o ${_out}/fdichk_neg.json
  OUTPUTS ${_out}/fdichk_neg.json ERR_LINES 1 ERR_REGEX "--rdim: must be at least 1")
fdi_cli_test(design_rdim_parity RC 2 CMD design ${_data}/plant.toml --method parity --ts 0.01 --rdim 2 -o ${_out}/fdichk_par.json
  OUTPUTS ${_out}/fdichk_par.json ERR_LINES 1 ERR_REGEX "--rdim: not with --method parity")
# A two-output generator through the runtime: thresholds on it, the replay detects the fault of the scenario.
fdi_cli_test(design_rdim2 RC 0 CMD design ${_data}/plant.toml --rdim 2 --ts 0.01 --json -o ${_out}/fdichk_rdim2.json
  OUTPUTS ${_out}/fdichk_rdim2.json OUT_REGEX "\"order\": 1,\n *\"rdim\": 2,"
  FILE_REGEX ${_out}/fdichk_rdim2.json "\"outputs\": 2," SETUP cli_fdichk_rdim2)
fdi_cli_test(design_rdim2_thresholds RC 0
  CMD thresholds ${_out}/fdichk_rdim2.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 20 -o ${_out}/fdichk_rdim2_thr.json
  OUTPUTS ${_out}/fdichk_rdim2_thr.json OUT_REGEX "20 fault-free runs" REQUIRES cli_fdichk_rdim2 SETUP cli_fdichk_rdim2_thr)
fdi_cli_test(design_rdim2_replay RC 0 CMD replay ${_out}/fdichk_rdim2_thr.json ${_out}/log.csv --json
  OUT_REGEX "\"kind\": \"detected\",\n *\"time\": 4\\.[0-9]*" REQUIRES "cli_log;cli_fdichk_rdim2_thr")
