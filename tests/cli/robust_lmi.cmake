# fdi design --method robust-lmi (included by tests/cli/CMakeLists.txt; issue 22, CONTRACTS section 15): the
# robust filter of the small plant (x' = -a x + u, a in [0.9, 1.1], two sensors with a fault each) over its box,
# its --json keys, the design file used unchanged by fdi thresholds (Monte Carlo over the box) and fdi replay
# (the step fault on y1 at 4 s is detected), the SDPA file of the LMI, the certified infeasible bound, bad input.
fdi_cli_test(design_robust_lmi_json RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --ts 0.01 -o ${_out}/robust_lmi.json --json
      --sdpa ${_out}/robust_lmi.dat-s
  OUTPUTS ${_out}/robust_lmi.json
  OUT_REGEX "\"beta\": null,.*\"gamma_guaranteed\": [0-9.e-]+,.*\"gamma_sampled_max\": [0-9.e-]+,.*\"name\": \"robust_lmi\",\n *\"order\": 1,.*\"sdp_status\": \"solved\",\n *\"signature\": \\[\n *1,\n *1\n *\\],.*\"vertices\": 2\n.*\"method\": \"robust-lmi\""
  FILE_REGEX ${_out}/robust_lmi.json "\"method\": \"robust-lmi\".*\"vertices\": 2"
  SETUP cli_robust_lmi)
fdi_cli_test(design_robust_lmi_sdpa RC 0 CMD sdp ${_out}/robust_lmi.dat-s --json
  OUT_REGEX "\"status\": \"solved\"" REQUIRES cli_robust_lmi)
fdi_cli_test(design_robust_lmi_thresholds RC 0
  CMD thresholds ${_out}/robust_lmi.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 20 --margin 1.3
      --threads 2 -o ${_out}/robust_lmi_thr.json
  OUTPUTS ${_out}/robust_lmi_thr.json OUT_REGEX "20 fault-free runs, margin 1.3" REQUIRES cli_robust_lmi
  SETUP cli_robust_lmi_thr)
fdi_cli_test(design_robust_lmi_replay RC 0 CMD replay ${_out}/robust_lmi_thr.json ${_out}/log.csv --json
  -o ${_out}/robust_lmi_trace.csv OUTPUTS ${_out}/robust_lmi_trace.csv
  OUT_REGEX "\"kind\": \"detected\",\n *\"time\": 4\\.[0-9]*" REQUIRES "cli_log;cli_robust_lmi_thr")
fdi_cli_test(design_robust_lmi_infeasible RC 1
  CMD design ${_data}/plant.toml --method robust-lmi --gamma-max 0.01 -o ${_out}/x_robust1.json --json
  OUTPUTS ${_out}/x_robust1.json OUT_REGEX "\"gamma_guaranteed\": null,.*\"sdp_status\": \"infeasible\""
  ERR_REGEX "robust-lmi: no filter \\(sdp_status infeasible\\)" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_transfer RC 2
  CMD design ${_data}/transfer/zuniga_henrion.toml --method robust-lmi -o ${_out}/x_robust2.json
  OUTPUTS ${_out}/x_robust2.json ERR_REGEX "zuniga_henrion.toml: transfer: robust-lmi: needs a state-space model" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_other_options RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --decouple f1 -o ${_out}/x_robust3.json
  OUTPUTS ${_out}/x_robust3.json ERR_REGEX "--method robust-lmi: --decouple.* do not apply" ERR_LINES 1)
# --faults (issue 22): the filter detects f1 only; f2 is a disturbance, its column of the default static Mr
# (the nominal DC gain I) zero in the provenance, the subset recorded there and in --json.
fdi_cli_test(design_robust_lmi_faults RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --faults f1 -o ${_out}/robust_lmi_f1.json --json
  OUTPUTS ${_out}/robust_lmi_f1.json
  OUT_REGEX "\"detected_faults\": \\[\n *\"f1\"\n *\\],.*\"reference_norm\": 1\\.0,.*\"sdp_status\": \"solved\""
  FILE_REGEX ${_out}/robust_lmi_f1.json "\"robust_lmi\": \\{\n *\"faults\": \\[\"f1\"\\],.*\"reference\": \\[\n *\\[1\\.0, 0\\.0\\],\n *\\[0\\.0, 0\\.0\\]\n *\\]")
# --faults f2 --reference identity: one residual, Mr = [0 1].
fdi_cli_test(design_robust_lmi_faults_identity RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --faults f2 --reference identity -o ${_out}/robust_lmi_f2id.json
  OUTPUTS ${_out}/robust_lmi_f2id.json
  FILE_REGEX ${_out}/robust_lmi_f2id.json "\"faults\": \\[\"f2\"\\],.*\"reference\": \\[\n *\\[0\\.0, 1\\.0\\]\n *\\]")
# The guarantee with --faults f1 holds on the written design against the reference with f2's column zero
# (fdi performance --reference, the frequency response at the nominal point): mm_error_f <= gamma_f (1 + 1e-6),
# for the default static Mr and for reference.toml (its dynamic reference gets a zero column for f2). Against the
# full reference.toml the same design fails the check (0.489 > gamma_f 0.0286): f2 is not matched, only bounded.
add_test(NAME cli_design_robust_lmi_faults_guarantee_static
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_guarantee.py $<TARGET_FILE:fdi>
    ${_data}/plant.toml static ${_out} --faults f1 --check ${_data}/robust_lmi/reference_static_f1.toml)
add_test(NAME cli_design_robust_lmi_faults_guarantee_dynamic
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_guarantee.py $<TARGET_FILE:fdi>
    ${_data}/plant.toml ${_data}/robust_lmi/reference.toml ${_out} --faults f1
    --check ${_data}/robust_lmi/reference_f1.toml)
set_tests_properties(cli_design_robust_lmi_faults_guarantee_static cli_design_robust_lmi_faults_guarantee_dynamic
  PROPERTIES LABELS cli)
# The same two --faults f1 SDPs re-solved by CSDP (data/robust_lmi/csdp_faults.sh -> csdp_faults.txt): static gamma
# 0.1097643 (all faults: 0.155), reference.toml gamma_ud + gamma_f 0.0797326; fdi agrees to 1e-6 relative.
add_test(NAME cli_design_robust_lmi_faults_csdp
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_csdp.py $<TARGET_FILE:fdi>
    ${_data}/plant.toml ${_data}/robust_lmi ${_out})
set_tests_properties(cli_design_robust_lmi_faults_csdp PROPERTIES LABELS cli)
fdi_cli_test(design_robust_lmi_faults_unknown RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --faults f1,f9 -o ${_out}/x_robust10.json
  OUTPUTS ${_out}/x_robust10.json ERR_REGEX "--faults: unknown fault 'f9'" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_faults_band RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --band 0.1,10 --faults f1 -o ${_out}/x_robust11.json
  OUTPUTS ${_out}/x_robust11.json ERR_REGEX "--faults.* do not apply" ERR_LINES 1)
fdi_cli_test(design_gamma_max_alone RC 2 CMD design ${_data}/plant.toml --gamma-max 1 -o ${_out}/x_robust4.json
  OUTPUTS ${_out}/x_robust4.json ERR_REGEX "--gamma-max/--sdpa: only with --method robust-lmi" ERR_LINES 1)
# --reference (issue 22 item 2): the dynamic reference, the two channels bounded separately, the sampled maps
# the same as the guaranteed ones (gamma_sampled_max <= gamma_guaranteed, checked in the unit tests at 1000 points).
# The exact reference of plant.toml is (f1 - f2)/sqrt(2), which y1 - y2 reproduces over the whole box: both bounds ~0.
fdi_cli_test(design_robust_lmi_reference_exact RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --reference exact -o ${_out}/robust_lmi_ref.json --json
  OUTPUTS ${_out}/robust_lmi_ref.json
  OUT_REGEX "\"gamma_f\": [0-9.e-]+,.*\"gamma_guaranteed\": [0-9.]+e-0[89],.*\"gamma_ud\": [0-9.e-]+,.*\"reference\": \"exact\",\n *\"reference_norm\": 1\\.0,.*\"sdp_status\": \"solved\""
  FILE_REGEX ${_out}/robust_lmi_ref.json "\"reference\": \\{.*\"source\": \"exact\"")
# A user's reference (f1 - f2)/(s + 2) (||Mr|| = 0.7071, at DC). The block-diagonal Lyapunov stage P = diag(P1, P2, P3)
# (filter error and reference states uncoupled) stops at gamma_f = sqrt(2)/4 = 0.353553, the static filter (y1 - y2)/4
# (sup_w |v - 1/(jw + 2)| least at v = 1/4); the coupled stage (one full Lyapunov matrix over plant, reference and
# filter states, the full-order filter of Scherer, Gahinet & Chilali 1997) follows the roll-off: gamma_f ~3e-6, below
# the hand observer L = [-99.5, 100.5], V = [0.005, 0.005] (0.00707 by fdi performance --reference; infimum 0).
fdi_cli_test(design_robust_lmi_reference_file RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --reference ${_data}/robust_lmi/reference.toml -o ${_out}/robust_lmi_ref2.json
  OUTPUTS ${_out}/robust_lmi_ref2.json
  OUT_REGEX "order 2\\) over 2 vertices\n.*gamma_guaranteed [0-9.]+e-0[5-7], gamma_sampled_max [0-9.e-]+ \\(\\|\\|Mr\\|\\| 0\\.707107\\)\n *reference .*reference\\.toml \\(order 1\\): gamma_ud [0-9.e-]+ \\(sampled [0-9.e-]+\\), gamma_f [0-9.]+e-0[5-7] .*\n  coupled Lyapunov matrix \\(block-diagonal stage: gamma_ud [0-9.e-]+, gamma_f 0\\.35355[0-9]*\\)")
# The guarantee holds on the written design: fdi performance --reference (frequency response at the nominal point,
# another code path) gives mm_error_f <= gamma_f (1 + 1e-6), and gamma_f is below the hand observer's 0.00707.
add_test(NAME cli_design_robust_lmi_reference_guarantee
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_guarantee.py $<TARGET_FILE:fdi>
    ${_data}/plant.toml ${_data}/robust_lmi/reference.toml ${_out} 0.00707)
set_tests_properties(cli_design_robust_lmi_reference_guarantee PROPERTIES LABELS cli)
# --sdpa is written only with the design: exit 1 (no filter below --gamma-max) writes neither file.
fdi_cli_test(design_robust_lmi_sdpa_on_failure RC 1
  CMD design ${_data}/plant.toml --method robust-lmi --gamma-max 0.01 -o ${_out}/x_robust8.json --sdpa ${_out}/x_robust8.dat-s
  OUTPUTS ${_out}/x_robust8.json ${_out}/x_robust8.dat-s ERR_REGEX "robust-lmi: no filter \\(sdp_status infeasible\\)" ERR_LINES 1)
# ... nor when the export fails after the solve (Tustin prewarped above the Nyquist frequency of --ts,
# refused by the discretization inside write_design): the SDPA file is written only after the design.
fdi_cli_test(design_robust_lmi_sdpa_export_failure RC 2
  CMD design ${_data}/plant.toml --method robust-lmi,tustin --ts 0.01 --prewarp 1000 -o ${_out}/x_robust8e.json
      --sdpa ${_out}/x_robust8e.dat-s
  OUTPUTS ${_out}/x_robust8e.json ${_out}/x_robust8e.dat-s ERR_REGEX "prewarp frequency must be below the Nyquist" ERR_LINES 1)
# --reference identity: the static reference Mr = I (one residual per fault); ||Mr||_2 = 1.
fdi_cli_test(design_robust_lmi_reference_identity RC 0
  CMD design ${_data}/plant.toml --method robust-lmi --reference identity -o ${_out}/robust_lmi_id.json --json
  OUTPUTS ${_out}/robust_lmi_id.json
  OUT_REGEX "\"reference\": \"identity\",\n *\"reference_norm\": 1\\.0,.*\"sdp_status\": \"solved\"")
# --max-work: the cap overridden (below the plant's work 3.9e3 here: refused naming the coordinate a, nothing written).
fdi_cli_test(design_robust_lmi_max_work RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --max-work 100 -o ${_out}/x_robust9.json
  OUTPUTS ${_out}/x_robust9.json
  ERR_REGEX "plant.toml: parameters: robust-lmi: 2 vertices of the box coordinates \\(a\\) give an SDP of work [0-9.e+]+ .*above the limit 100" ERR_LINES 1)
# --max-work must be a finite number > 0 (review 5: -5 and nan fell back to the default, inf removed the cap).
foreach(_w IN ITEMS 0 -5 nan inf 1e400)
  string(MAKE_C_IDENTIFIER "${_w}" _wid)
  fdi_cli_test(design_robust_lmi_max_work_bad_${_wid} RC 2
    CMD design ${_data}/plant.toml --method robust-lmi --max-work=${_w} -o ${_out}/x_robust_w_${_wid}.json
    OUTPUTS ${_out}/x_robust_w_${_wid}.json ERR_REGEX "--max-work" ERR_LINES 1)
endforeach()
fdi_cli_test(design_robust_lmi_reference_unstable RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --reference ${_data}/robust_lmi/reference_unstable.toml -o ${_out}/x_robust5.json
  OUTPUTS ${_out}/x_robust5.json ERR_REGEX "reference_unstable.toml: matrices.A: robust-lmi: the reference is not stable" ERR_LINES 1)
fdi_cli_test(design_robust_lmi_reference_not_a_fault RC 2
  CMD design ${_data}/plant.toml --method robust-lmi --reference ${_data}/robust_lmi/reference_not_a_fault.toml -o ${_out}/x_robust6.json
  OUTPUTS ${_out}/x_robust6.json ERR_REGEX "reference_not_a_fault.toml: inputs.f9: 'f9' is not a fault of" ERR_LINES 1)
# The work cap (robust_lmi_work > kMaxRobustLmiWork = 1e9): 4096 vertices of a six-state plant, 7.2e9, refused before any solve.
fdi_cli_test(design_robust_lmi_work_cap RC 2
  CMD design ${_data}/robust_lmi/many_parameters.toml --method robust-lmi -o ${_out}/x_robust7.json
  OUTPUTS ${_out}/x_robust7.json
  ERR_REGEX "many_parameters.toml: parameters: robust-lmi: 4096 vertices of the box coordinates \\(p1, p2, .*p12\\) give an SDP of work 7\\.2[0-9]*e\\+09 .*above the limit 1e\\+09" ERR_LINES 1)
# The worst case found by fdi select's box search (robustness_gamma: grid, NLopt DIRECT-L, BOBYQA) on the map the
# filter guarantees, started from the worst sampled point: gamma_sampled_max <= gamma_worst_found <= gamma_guaranteed
# (1 + 1e-6), its point inside the box, the same figure in the provenance (check_robust_lmi_worst.py), on the robust
# test plants of tests/unit/synthesis/data and this directory's plant, static and dynamic references.
set(_rdata ${PROJECT_SOURCE_DIR}/tests/unit/synthesis/data)
add_test(NAME cli_design_robust_lmi_worst_static
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_worst.py $<TARGET_FILE:fdi> ${_out}/worst_static
    ${_rdata}/robust_affine.toml ${_rdata}/robust_discrete.toml ${_rdata}/robust_nonaffine.toml
    ${_rdata}/robust_input_uncertain.toml ${_data}/plant.toml "${_data}/plant.toml@--faults@f1")
add_test(NAME cli_design_robust_lmi_worst_reference
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robust_lmi_worst.py $<TARGET_FILE:fdi> ${_out}/worst_reference
    "${_rdata}/robust_affine.toml@--reference@exact" "${_rdata}/robust_discrete.toml@--reference@exact"
    "${_rdata}/robust_nonaffine.toml@--reference@exact" "${_rdata}/robust_input_uncertain.toml@--reference@exact"
    "${_data}/plant.toml@--reference@${_data}/robust_lmi/reference.toml")
set_tests_properties(cli_design_robust_lmi_worst_static cli_design_robust_lmi_worst_reference PROPERTIES LABELS cli)
# designs/wheel_drive (A uncertain, 256 vertices): the plant has no common Lyapunov matrix over the vertices
# (plant_common_lyapunov: phase I max t = -0.0802 with trace P = 1 after balancing; CVXOPT on the same problem
# -0.0802), which every stage's LMI contains: certified infeasible at any gamma, in well under a second, nothing
# written, exit 1 (before: phase I of the filter's SDP stalled at t ~ -3e-9, "sdp_status failed", 26 s).
fdi_cli_test(design_robust_lmi_no_common_lyapunov RC 1
  CMD design ${_designs}/wheel_drive/model.toml --method robust-lmi --reference exact -o ${_out}/x_robust_wd.json --json
  OUTPUTS ${_out}/x_robust_wd.json
  OUT_REGEX "\"coupled_stage\": \"not solved: its LMI contains the plant's common Lyapunov matrix too.*\"plant_lyapunov\": \"infeasible\",.*\"sdp_status\": \"infeasible\""
  ERR_REGEX "no filter \\(sdp_status infeasible\\): no common Lyapunov matrix of the plant over the 256 vertices of the box .*phase I max t <= -0\\.08.*not even r = 0" ERR_LINES 1)
