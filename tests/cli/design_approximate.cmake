# fdi design --method approximate (included by tests/cli/CMakeLists.txt; CONTRACTS.md section 10): the
# wheel drive of Touati et al. 2012 with its three measurement-error inputs w (the standard case: Rw
# co-inner, gamma_w = 1, gap = gap_bound), --rdim 1 (gap below the bound), fdi performance of the
# written design (the same gap), the pendulum (w enters like u: noise-free, gap infinite), and bad input.
set(_wd ${_designs}/wheel_drive/model.toml)
fdi_cli_test(design_approx_wheel_json RC 0 CMD design ${_wd} --method approximate --json -o ${_out}/approx_wheel.json
  OUTPUTS ${_out}/approx_wheel.json
  OUT_REGEX "\"gamma_w\": (1\\.0000000000|0\\.9999999999)[0-9]*,\n *\"gap\": 0\\.75665026658[0-9]*,\n *\"gap_bound\": 0\\.75665026658[0-9]*,.*\"kind\": \"standard\".*\"rdim\": 2,.*\"status\": \"solved\""
  FILE_REGEX ${_out}/approx_wheel.json "\"method\": \"approximate\".*\"approximate\": {\"basis_rows\": 2, \"kind\": \"standard\", \"rdim\": 2, \"status\": \"solved\"}"
  SETUP cli_approx_wheel)
fdi_cli_test(design_approx_wheel_performance RC 0 CMD performance ${_out}/approx_wheel.json ${_wd} --json
  OUT_REGEX "\"gamma_w\": (1\\.0000000000|0\\.9999999999)[0-9]*,\n *\"gap\": 0\\.75665026658[0-9]*," REQUIRES cli_approx_wheel)
fdi_cli_test(design_approx_wheel_rdim1 RC 0 CMD design ${_wd} --method approximate --rdim 1 -o ${_out}/approx_wheel1.json
  OUTPUTS ${_out}/approx_wheel1.json OUT_REGEX "r1 +3 +1 +0\\.60274[0-9]* +1 +0\\.60274[0-9]* +0\\.75665[0-9]* +solved\n")
fdi_cli_test(design_approx_wheel_ts RC 0 CMD design ${_wd} --method approximate,tustin --ts 0.001 -o ${_out}/approx_wheel_d.json
  OUTPUTS ${_out}/approx_wheel_d.json OUT_REGEX "discretized at ts = 0\\.001 s \\(tustin\\)")
fdi_cli_test(design_approx_pendulum RC 0 CMD design ${_designs}/pendulum/model.toml --method approximate --json -o ${_out}/approx_pendulum.json
  OUTPUTS ${_out}/approx_pendulum.json
  OUT_REGEX "\"gap\": null,\n *\"gap_bound\": null,\n *\"gap_infinite\": true,.*\"kind\": \"noise_free\"")
fdi_cli_test(design_approx_no_w RC 2 CMD design ${_designs}/vehicle/model.toml --method approximate -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "vehicle/model.toml: inputs.w: the model has no noise inputs" ERR_LINES 1)
fdi_cli_test(design_approx_no_solution RC 1
  CMD design ${_wd} --method approximate --faults f_U --exclusive -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "numerical failure: no approximate detection filter: no residual decouples u and d and the faults f_i, f_omega_e, f_omega_s and detects f_U" ERR_LINES 1)
fdi_cli_test(design_approx_all RC 2 CMD design ${_wd} --method approximate --all -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "--all/--spec: not with --method approximate" ERR_LINES 1)
fdi_cli_test(design_rdim_exact RC 2 CMD design ${_wd} --rdim 2 -o ${_out}/approx_x.json
  OUTPUTS ${_out}/approx_x.json ERR_REGEX "--rdim: only with --method approximate" ERR_LINES 1)
