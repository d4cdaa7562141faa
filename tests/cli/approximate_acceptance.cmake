# fdi design --method approximate --gamma-level and the acceptance examples of issue 15 (included by
# tests/cli/CMakeLists.txt; CONTRACTS.md section 10). --gamma-level g (Varga's admissible noise
# attenuation level, afdsyn's gamma): the wheel drive's filter scaled to gamma_w = g = 0.01, the gap
# 0.75665 of the unscaled design (= gap_bound) unchanged, beta = g gap; fdi performance of the written
# file measures the same; bad input.
set(_wd ${_designs}/wheel_drive/model.toml)
fdi_cli_test(design_approx_gamma_level RC 0
  CMD design ${_wd} --method approximate --gamma-level 0.01 --json -o ${_out}/approx_gamma_level.json
  OUTPUTS ${_out}/approx_gamma_level.json SETUP cli_approx_gamma_level
  OUT_REGEX "\"gamma_level\": 0\\.01,.*\"beta\": 0\\.0075665026658[0-9]*,.*\"gamma_w\": (0\\.01|0\\.0100000000[0-9]*|0\\.00999999999[0-9]*),\n *\"gap\": 0\\.75665026658[0-9]*,\n *\"gap_bound\": 0\\.75665026658[0-9]*,.*\"status\": \"solved\""
  FILE_REGEX ${_out}/approx_gamma_level.json "\"gamma_level\": 0\\.01,[ \n]*\"method\": \"approximate\"")
fdi_cli_test(design_approx_gamma_level_performance RC 0 CMD performance ${_out}/approx_gamma_level.json ${_wd} --json
  OUT_REGEX "\"beta\": 0\\.0075665026658[0-9]*,.*\"gamma_w\": (0\\.01|0\\.0100000000[0-9]*|0\\.00999999999[0-9]*),\n *\"gap\": 0\\.75665026658[0-9]*,"
  REQUIRES cli_approx_gamma_level)
fdi_cli_test(design_approx_gamma_level_negative RC 2
  CMD design ${_wd} --method approximate --gamma-level -1 -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "--gamma-level: must be a finite noise level > 0" ERR_LINES 1)
fdi_cli_test(design_approx_gamma_level_exact RC 2 CMD design ${_wd} --gamma-level 2 -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "--gamma-level: only with --method approximate" ERR_LINES 1)
# The pendulum (w = xi, designs/pendulum/README.md): the approximate detector of f_theta (noise-free: gap
# infinite) against Tan & Habib's BRL observer written as a residual generator r = f^ (beta 1, gamma_w =
# ||xi -> e_f||_inf of fdi reconstruct, gap = 1/gamma 103.7), both measured by fdi performance.
if(EXISTS /usr/bin/python3)
  add_test(NAME cli_approx_pendulum_vs_brl
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_pendulum_afd_brl.py $<TARGET_FILE:fdi>
            ${_designs}/pendulum/model.toml ${_out})
  set_tests_properties(cli_approx_pendulum_vs_brl PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
# The non-standard case (Varga 2017, Example 5.6, data/varga_ex5_6.toml: Rw strictly proper, the faults
# with a feedthrough; Gw~ of rank 1 below the 2 rows of N, Example 5.9): one noise-free row (y2 - Gu2 u,
# it sees f2) and the regularized design of the other row for f1, status solved_suboptimal, reports its
# achieved gap (17491, above the published 3 of the book's filter; 17219 before the noise-free row, when
# both rows were regularized); its bound is unbounded (null here; ApproximateDetection.VargaExample5_6
# checks +inf).
fdi_cli_test(design_approx_nonstandard_bound RC 0
  CMD design ${_data}/varga_ex5_6.toml --method approximate --gamma-level 1 --json -o ${_out}/approx_ex5_6.json
  OUTPUTS ${_out}/approx_ex5_6.json
  OUT_REGEX "\"gamma_w\": (1\\.0|0\\.99999999[0-9]*|1\\.00000000[0-9]*),\n *\"gap\": 1749[0-9]\\.[0-9]*,\n *\"gap_bound\": null,.*\"kind\": \"regularized\",.*\"noise_free_faults\": \\[\n *\"f2\"\n *\\],\n *\"noise_free_rows\": 1,.*\"status\": \"solved_suboptimal\""
  FILE_REGEX ${_out}/approx_ex5_6.json "\"approximate\": {[ \n]*\"basis_rows\": 2,[ \n]*\"kind\": \"regularized\",[ \n]*\"noise_free_faults\": \\[[ \n]*\"f2\"[ \n]*\\],[ \n]*\"noise_free_rows\": 1,[ \n]*\"rdim\": 2,")
