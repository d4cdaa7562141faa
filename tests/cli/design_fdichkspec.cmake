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

# --atol / --rtol: one absolute threshold max(atol, rtol * ||plant||) for every rank decision of the
# synthesis (tol::user_rank_tolerance). data/tolerance/near_rank_deficient.toml: d reaches y2 through a
# coupling of 1e-7 (plant size 2): seen by the default rule (nullspace dimension 1, signature [1 0]),
# treated as zero by --rtol 1e-6 (tol 2e-6) or --atol 1e-6 (dimension 2, the three signatures of the
# plant without d); then f2 becomes detectable by an exact design, which the default refuses.
set(_near ${_data}/tolerance/near_rank_deficient.toml)
fdi_cli_test(tolerance_signatures_default RC 0 CMD signatures ${_near} --json
  OUT_REGEX "\"count\": 1,.*\"rdims\": \\[\n *1\n *\\],\n *\"signatures\": \\[\n *\\[\n *1,\n *0\n *\\]\n *\\]")
fdi_cli_test(tolerance_signatures_rtol RC 0 CMD signatures ${_near} --json --rtol 1e-6
  OUT_REGEX "\"count\": 3,.*\"rdims\": \\[\n *2,\n *1,\n *1\n *\\]")
fdi_cli_test(tolerance_signatures_atol RC 0 CMD signatures ${_near} --json --atol 1e-6
  OUT_REGEX "\"count\": 3,.*\"rdims\": \\[\n *2,\n *1,\n *1\n *\\]")
fdi_cli_test(tolerance_signatures_rtol_tight RC 0 CMD signatures ${_near} --json --rtol 1e-9
  OUT_REGEX "\"count\": 1,.*\"rdims\": \\[\n *1\n *\\]")
fdi_cli_test(tolerance_design_default RC 1 CMD design ${_near} -o ${_out}/tol_near.json
  OUTPUTS ${_out}/tol_near.json ERR_LINES 1
  ERR_REGEX "near_rank_deficient.toml: faults f1,f2: not detectable with the decoupling asked: f2\n")
fdi_cli_test(tolerance_design_rtol RC 0 CMD design ${_near} --rtol 1e-6 --json -o ${_out}/tol_near_rtol.json
  OUTPUTS ${_out}/tol_near_rtol.json OUT_REGEX "\"nullspace_dim\": 2,.*\"signature\": \\[\n *1,\n *1\n *\\]")
fdi_cli_test(tolerance_rtol_bad RC 2 CMD signatures ${_near} --rtol -1 ERR_LINES 1 ERR_REGEX "--rtol: must be in .0, 1. \\(0: the default rule\\)")
fdi_cli_test(tolerance_atol_bad RC 2 CMD design ${_near} --atol inf -o ${_out}/tol_bad.json
  OUTPUTS ${_out}/tol_bad.json ERR_LINES 1 ERR_REGEX "--atol: must be a finite number >= 0")
fdi_cli_test(tolerance_not_parity RC 2 CMD design ${_near} --method parity --ts 0.1 --rtol 1e-6 -o ${_out}/tol_par.json
  OUTPUTS ${_out}/tol_par.json ERR_LINES 1 ERR_REGEX "--atol/--rtol: only with the nullspace method")

# Synthesis errors reached from the command line name the model file and the faults of the request
# (issue 17 item 4): one line, exit 1, no output.
fdi_cli_test(design_error_names_file_faults RC 1 CMD design ${_tf}/varga_ex5_2_ss.toml -o ${_out}/err_ex52.json
  OUTPUTS ${_out}/err_ex52.json ERR_LINES 1
  ERR_REGEX "^fdi: numerical failure: [^\n]*varga_ex5_2_ss.toml: faults f1,f2: not detectable with the decoupling asked: f1\n$")
fdi_cli_test(design_error_names_file_decoupled RC 1
  CMD design ${_tf}/varga_ex5_2_tf.toml --faults f1 --exclusive -o ${_out}/err_ex52b.json
  OUTPUTS ${_out}/err_ex52b.json ERR_LINES 1
  ERR_REGEX "varga_ex5_2_tf.toml: faults f1: the left nullspace of .Gu Gd. I 0. is empty: no exact residual exists\n$")
fdi_cli_test(design_error_bank_names_rows RC 1
  CMD design ${_near} --spec ${_data}/tolerance/rows_f2.json -o ${_out}/err_bank.json
  OUTPUTS ${_out}/err_bank.json ERR_LINES 1
  ERR_REGEX "near_rank_deficient.toml: no generator could be designed: row 1, faults f2: the left nullspace of .Gu Gd. I 0. is empty: no exact residual exists. row 2, faults f1,f2: not detectable with the decoupling asked: f2\n$")
fdi_cli_test(design_error_parity_names_file RC 1
  CMD design ${_near} --method parity --ts 0.1 --faults f2 -o ${_out}/err_par.json
  OUTPUTS ${_out}/err_par.json ERR_LINES 1 ERR_REGEX "near_rank_deficient.toml: faults f2: ")

# --hdesign H.json (efdsyn's HDesign): Q = H * the simple nullspace basis. The round trip of
# FaultDetectionTools.jl's test_efdsyn.jl (each generator's reported "hdesign" designs it again), a chosen
# H on the vehicle (the last basis row, of degree 1, alone: order 1, detecting f_r; the two rows of degree 0: a
# static pair; the last row alone for every fault misses f_DB and f_axbar: exit 1, named), and
# the refusals naming the file and the key.
set(_hd ${_data}/hdesign)
if(EXISTS /usr/bin/python3)
  set(_hdn 0)
  foreach(_case "${_designs}/vehicle/model.toml" "${_designs}/vehicle/model.toml|--rdim|3"
                "${_data}/plant.toml|--rdim|2" "${_designs}/wheel_drive/model.toml"
                "${_data}/plant.toml|--spec|${_data}/plant_bank_spec.json")
    string(REPLACE "|" ";" _args "${_case}")
    list(GET _args 0 _m)
    list(REMOVE_AT _args 0)
    math(EXPR _hdn "${_hdn} + 1")
    add_test(NAME cli_design_hdesign_round_trip_${_hdn}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_design_fdichkspec.py hdesign $<TARGET_FILE:fdi> ${_m} ${_out} ${_args})
    set_tests_properties(cli_design_hdesign_round_trip_${_hdn} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  endforeach()
endif()
fdi_cli_test(design_hdesign_last_row RC 0 CMD design ${_designs}/vehicle/model.toml --faults f_r --hdesign ${_hd}/vehicle_last_row.json --json
  -o ${_out}/hd_last.json OUTPUTS ${_out}/hd_last.json
  OUT_REGEX "\"hdesign\": \\[\n *\\[\n *0\\.0,\n *0\\.0,\n *0\\.0,\n *1\\.0\n *\\]\n *\\],.*\"order\": 1,\n *\"rdim\": 1,")
fdi_cli_test(design_hdesign_static_pair RC 0 CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_static_pair.json --json
  -o ${_out}/hd_pair.json OUTPUTS ${_out}/hd_pair.json OUT_REGEX "\"order\": 0,\n *\"rdim\": 2,")
fdi_cli_test(design_hdesign_columns RC 2 CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_three_columns.json
  -o ${_out}/hd_bad.json OUTPUTS ${_out}/hd_bad.json ERR_LINES 1
  ERR_REGEX "vehicle_three_columns.json: H: 3 columns. the left nullspace basis has 4 rows \\(expected 4 columns\\)")
fdi_cli_test(design_hdesign_rank RC 2 CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_rank_deficient.json
  -o ${_out}/hd_bad.json OUTPUTS ${_out}/hd_bad.json ERR_LINES 1
  ERR_REGEX "vehicle_rank_deficient.json: H: is not of full row rank \\(rank 1 of 2 rows\\)")
fdi_cli_test(design_hdesign_not_number RC 2 CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_not_number.json
  -o ${_out}/hd_bad.json OUTPUTS ${_out}/hd_bad.json ERR_LINES 1 ERR_REGEX "vehicle_not_number.json: H.0..1.: must be a finite number")
fdi_cli_test(design_hdesign_bank_count RC 2
  CMD design ${_data}/plant.toml --spec ${_data}/plant_bank_spec.json --hdesign ${_hd}/bank_one_matrix.json -o ${_out}/hd_bad.json
  OUTPUTS ${_out}/hd_bad.json ERR_LINES 1 ERR_REGEX "bank_one_matrix.json: rows: has 1 matrices. the bank has 2 rows")
fdi_cli_test(design_hdesign_single_needs_H RC 2
  CMD design ${_data}/plant.toml --hdesign ${_hd}/bank_one_matrix.json -o ${_out}/hd_bad.json
  OUTPUTS ${_out}/hd_bad.json ERR_LINES 1 ERR_REGEX "bank_one_matrix.json: H: missing")
fdi_cli_test(design_hdesign_rdim_differs RC 2
  CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_static_pair.json --rdim 3 -o ${_out}/hd_bad.json
  OUTPUTS ${_out}/hd_bad.json ERR_LINES 1 ERR_REGEX "--rdim: 3 differs from the 2 rows of .*vehicle_static_pair.json H")
fdi_cli_test(design_hdesign_misses_faults RC 1 CMD design ${_designs}/vehicle/model.toml --hdesign ${_hd}/vehicle_last_row.json
  -o ${_out}/hd_bad.json OUTPUTS ${_out}/hd_bad.json ERR_LINES 1
  ERR_REGEX "vehicle/model.toml: faults f_deltaF,[^ ]*f_axbar: no combination of the basis rows detected every fault.*f_DB.*f_axbar")
