# fdi design: the synthesis status of each generator (CONTRACTS.md section 9). A solved_inaccurate
# generator whose achieved signature differs from the requested one (a fault to decouple has a nonzero
# R_fj) is refused: exit 1, one line naming the model, the row and the leaking faults, no file. The vehicle
# row decoupling f_TML, f_TMR, f_DB, f_ay, f_axbar: with --rtol 1e-6 the rank decisions merge the f_TML,
# f_TMR directions and the generator leaks them (decoupling residual 6.9e-7 against the bound 1e-8);
# without --rtol the same row is solved (residual ~3e-16) with the requested signature 11...11..
fdi_cli_test(design_leak_spec_vehicle RC 1
  CMD design ${_designs}/vehicle/model.toml --spec ${_data}/vehicle_leak_spec.json --rtol 1e-6 -o ${_out}/leak_spec.json
  OUTPUTS ${_out}/leak_spec.json ERR_LINES 1
  ERR_REGEX "vehicle/model.toml: row 1: f_TML, f_TMR should be decoupled but leak \\(decoupling residual [0-9.]+e-0[5-8]\\)")
fdi_cli_test(design_leak_exclusive_vehicle RC 1
  CMD design ${_designs}/vehicle/model.toml --faults f_deltaF,f_deltaR,f_beta,f_r --exclusive --rtol 1e-6 -o ${_out}/leak_excl.json
  OUTPUTS ${_out}/leak_excl.json ERR_LINES 1
  ERR_REGEX "vehicle/model.toml: faults f_deltaF,f_deltaR,f_beta,f_r: f_TML, f_TMR should be decoupled but leak")
fdi_cli_test(design_status_spec_vehicle RC 0
  CMD design ${_designs}/vehicle/model.toml --spec ${_data}/vehicle_leak_spec.json --json -o ${_out}/status_spec.json
  OUTPUTS ${_out}/status_spec.json
  OUT_REGEX "\"message\": \"\",.*\"signature\": \\[\n *1,\n *1,\n *0,\n *0,\n *0,\n *1,\n *1,\n *0,\n *0\n *\\],.*\"status\": \"solved\"")
# solved_inaccurate with the requested signature (nothing to decouple; the order is above the least order
# with --rtol 1e-6): written, the status in --json, one warning line on standard error.
fdi_cli_test(design_inaccurate_warning_wheel_drive RC 0
  CMD design ${_designs}/wheel_drive/model.toml --rtol 1e-6 --json -o ${_out}/inaccurate_wd.json
  OUTPUTS ${_out}/inaccurate_wd.json ERR_LINES 1
  ERR_REGEX "fdi: warning: .*wheel_drive/model.toml: r1 \\(faults [^)]*\\): solved_inaccurate: order 3 exceeds the least order 2"
  OUT_REGEX "\"message\": \"order 3 exceeds the least order 2.*\"status\": \"solved_inaccurate\"")
# solved_inaccurate whose decoupling residual is far above the bound with nothing to decouple among the
# faults: the controls and disturbances reach the residual (dc_motor, --rtol 1e-6: 0.10 above the
# bound max(1e-8, rtol)), not a
# decoupling generator: refused, exit 1, no file.
fdi_cli_test(design_not_decoupled_dc_motor RC 1
  CMD design ${_designs}/dc_motor/model.toml --rtol 1e-6 -o ${_out}/not_decoupled_dcm.json
  OUTPUTS ${_out}/not_decoupled_dcm.json ERR_LINES 1
  ERR_REGEX "dc_motor/model.toml: faults f_U,f_I,f_phi_g: the controls and disturbances are not decoupled \\(decoupling residual [0-9.]+e-0[0-9] > 1e-06\\)")
