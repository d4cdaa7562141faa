# fdi sdp (included by tests/cli/CMakeLists.txt; CONTRACTS.md section 10): SDPA sparse files whose
# optimum CSDP 6.2 gives (data/sdp/README.md: the command and its numbers), the classifications,
# and bad input (exit 2, one line naming the file). The objectives are matched to the digits that
# a relative gap of 1e-8 (the default --tol) or 1e-9 leaves: within 2.4e-8 of CSDP's value.
set(_sdp ${_data}/sdp)
# SDPA manual's Example 1: CSDP -41.9 (primal and dual objective), x = (-1.1, -2.7375, -0.55).
fdi_cli_test(sdp_example1_json RC 0 CMD sdp ${_sdp}/example1.dat-s --json
  OUT_REGEX "\"cpu_s\": [0-9.e-]+,.*\"iterations\": [0-9]+,.*\"newton_steps\": [0-9]+,\n *\"objective\": -41\\.(899999|900000)[0-9]*,\n *\"status\": \"solved\",\n *\"x\": \\[\n *-1\\.(09999|10000)[0-9]*,\n *-2\\.737(49|50)[0-9]*,\n *-0\\.5(4999|5000)[0-9]*\n *\\]")
# min trace P, A'P + PA + I <= 0, P >= 0: the Lyapunov solution, trace 5/6 (CSDP 0.83333333).
fdi_cli_test(sdp_lyapunov_text RC 0 CMD sdp ${_sdp}/lyapunov2.dat-s --tol 1e-9
  OUT_REGEX "^status solved\nobjective 0\\.83333333[2-4][0-9]*\niterations [0-9]+  newton_steps [0-9]+  cpu_s [0-9.e-]+\nx 0\\.(49999999|50000000)[0-9]* 0\\.(24999999|25000000)[0-9]* 0\\.(33333333)[0-9]*\n")
# CSDP: "SDP is dual infeasible" (its dual is SDPA's primal): never "solved".
fdi_cli_test(sdp_infeasible_json RC 0 CMD sdp ${_sdp}/infeasible.dat-s --json
  OUT_REGEX "\"objective\": null,\n *\"status\": \"infeasible\",\n *\"x\": null")
# CSDP: "SDP is primal infeasible", i.e. SDPA's primal unbounded below.
fdi_cli_test(sdp_unbounded_json RC 0 CMD sdp ${_sdp}/unbounded.dat-s --json
  OUT_REGEX "\"objective\": null,\n *\"status\": \"unbounded\",\n *\"x\": null")
fdi_cli_test(sdp_truncated RC 2 CMD sdp ${_sdp}/truncated.dat-s --json
  ERR_REGEX "^fdi: [^\n]*truncated\\.dat-s: SDPA sparse format: missing an objective coefficient\n$" ERR_LINES 1)
# A 100000-wide block (80 GB of G_0 if allocated): refused from the header (docs/limits.md).
fdi_cli_test(sdp_block_beyond_limit RC 2 CMD sdp ${_sdp}/huge_block.dat-s --json
  ERR_REGEX "^fdi: [^\n]*huge_block\\.dat-s: SDPA sparse format: block 1 size 100000 exceeds the limit 10000 \\(SdpaLimits::max_block_size\\)\n$" ERR_LINES 1)
fdi_cli_test(sdp_missing_file RC 2 CMD sdp ${_sdp}/no_such_file.dat-s
  ERR_REGEX "no_such_file\\.dat-s" ERR_LINES 1)
fdi_cli_test(sdp_bad_tol RC 2 CMD sdp ${_sdp}/example1.dat-s --tol 2
  ERR_REGEX "^fdi: --tol: expected a relative gap in \\(0, 1\\), found 2\n$" ERR_LINES 1)
