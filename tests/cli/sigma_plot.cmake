# fdi plot --sigma (included by tests/cli/CMakeLists.txt; CONTRACTS.md section 12, issue 20 item 2):
# the SVGs of the vehicle (three dynamic generators of sigma_vehicle_spec.json) and of the pendulum
# (the exact design of fdi design), and of both plants' groups, each checked by check_sigma.py: the
# --json curves against NumPy on the model's own matrices (Rf per fault, Rw, Rd, the leak over the
# box's vertices) to 1e-9 of the product's scale, and the SVG parsed (a panel per generator, axis
# titles, a titled group per curve, every point where the decade ticks put the JSON's value).
# Bad input: exit 2, one line naming the file and key, no SVG.
set(_fdi $<TARGET_FILE:fdi>)
fdi_cli_test(sigma_vehicle_design RC 0
  CMD design ${_designs}/vehicle/model.toml --spec ${_data}/sigma_vehicle_spec.json -o ${_out}/sigma_vehicle.json
  OUTPUTS ${_out}/sigma_vehicle.json SETUP cli_sigma_vehicle)
fdi_cli_test(sigma_pendulum_design RC 0 CMD design ${_designs}/pendulum/model.toml -o ${_out}/sigma_pendulum.json
  OUTPUTS ${_out}/sigma_pendulum.json SETUP cli_sigma_pendulum)
# A ZOH-discretized design (ts = 0.01 s) of the continuous pendulum: compared with the model discretized by
# the design's method, frequencies up to Nyquist (pi / ts), no leak curve (a note instead).
fdi_cli_test(sigma_pendulum_zoh_design RC 0 CMD design ${_designs}/pendulum/model.toml --ts 0.01 -o ${_out}/sigma_pendulum_zoh.json
  OUTPUTS ${_out}/sigma_pendulum_zoh.json SETUP cli_sigma_pendulum_zoh)
fdi_cli_test(sigma_pendulum_zoh_text RC 0
  CMD plot --sigma ${_out}/sigma_pendulum_zoh.json ${_designs}/pendulum/model.toml -o ${_out}/sigma_pz.svg
  OUTPUTS ${_out}/sigma_pz.svg OUT_REGEX "2 curve\\(s\\), 400 frequencies in \\[0\\.001, 314\\.2\\] rad/s"
  FILE_REGEX ${_out}/sigma_pz.svg "leak: not drawn for a discrete generator of the continuous model"
  REQUIRES cli_sigma_pendulum_zoh)
if(EXISTS /usr/bin/python3)
foreach(_case vehicle pendulum pendulum_zoh)
  string(REGEX REPLACE "_zoh$" "" _model ${_case})
  add_test(NAME cli_sigma_${_case}_check
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sigma.py ${_fdi} ${_out}/sigma_${_case}.svg
            ${_designs}/${_model}/model.toml ${_out}/sigma_${_case}.json 1e-9)
  set_tests_properties(cli_sigma_${_case}_check PROPERTIES LABELS cli SKIP_RETURN_CODE 77
    FIXTURES_REQUIRED cli_sigma_${_case})
  if(_case STREQUAL "pendulum_zoh")
    continue()
  endif()
  add_test(NAME cli_sigma_${_case}_plant_check
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sigma.py ${_fdi} ${_out}/sigma_${_case}_plant.svg
            ${_designs}/${_case}/model.toml 1e-9)
  set_tests_properties(cli_sigma_${_case}_plant_check PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()
endif()
fdi_cli_test(sigma_vehicle_text RC 0 CMD plot --sigma ${_out}/sigma_vehicle.json ${_designs}/vehicle/model.toml -o ${_out}/sigma_v.svg
  OUTPUTS ${_out}/sigma_v.svg OUT_REGEX "wrote .*sigma_v.svg: 3 panel\\(s\\), 30 curve\\(s\\), 400 frequencies in \\[0\\.01, 1000\\] rad/s"
  FILE_REGEX ${_out}/sigma_v.svg "<title>r2: Rf f_beta</title>.*<title>r2: leak</title>.*leak: max over 8 of the 8 vertices"
  REQUIRES cli_sigma_vehicle)
fdi_cli_test(sigma_bad_input RC 2 CMD plot --sigma ${_data}/sigma_bad_input.json ${_designs}/pendulum/model.toml -o ${_out}/x_sigma1.svg
  OUTPUTS ${_out}/x_sigma1.svg ERR_LINES 1
  ERR_REGEX "sigma_bad_input.json: residual_generators\\[0\\]\\.inputs\\[0\\]: 'x_meas' is not an output or control input of .*pendulum/model.toml")
fdi_cli_test(sigma_no_group RC 2 CMD plot --sigma ${_designs}/vehicle/model.toml --maps Gu,Gw -o ${_out}/x_sigma2.svg
  OUTPUTS ${_out}/x_sigma2.svg ERR_LINES 1 ERR_REGEX "vehicle/model.toml: inputs\\.w: the model has no w inputs \\(Gw\\)")
fdi_cli_test(sigma_design_no_group RC 2
  CMD plot --sigma ${_out}/sigma_vehicle.json ${_designs}/vehicle/model.toml --maps Rd -o ${_out}/x_sigma3.svg
  OUTPUTS ${_out}/x_sigma3.svg ERR_LINES 1 ERR_REGEX "vehicle/model.toml: inputs\\.d: the model has no d inputs \\(Rd\\)"
  REQUIRES cli_sigma_vehicle)
fdi_cli_test(sigma_other_model RC 2 CMD plot --sigma ${_out}/sigma_pendulum.json ${_designs}/vehicle/model.toml -o ${_out}/x_sigma4.svg
  OUTPUTS ${_out}/x_sigma4.svg ERR_LINES 1 ERR_REGEX "sigma_pendulum.json: faults\\[0\\]: 'f_theta' is not a fault of"
  REQUIRES cli_sigma_pendulum)
fdi_cli_test(sigma_observer_only RC 2 CMD plot --sigma ${_out}/pendulum_design.json ${_designs}/pendulum/model.toml -o ${_out}/x_sigma5.svg
  OUTPUTS ${_out}/x_sigma5.svg ERR_LINES 1 ERR_REGEX "pendulum_design.json: residual_generators: the design has no residual generators"
  REQUIRES cli_pendulum_design)
fdi_cli_test(sigma_design_without_model RC 2 CMD plot --sigma ${_out}/sigma_pendulum.json -o ${_out}/x_sigma6.svg
  OUTPUTS ${_out}/x_sigma6.svg ERR_LINES 1 ERR_REGEX "give the model file too" REQUIRES cli_sigma_pendulum)
# --points beyond kMaxSigmaPoints (100,000; --points 20000000 took 1.9 GB before the cap): refused before any work.
fdi_cli_test(sigma_points_limit RC 2 CMD plot --sigma ${_designs}/pendulum/model.toml --points 20000000 -o ${_out}/x_sigma8.svg
  OUTPUTS ${_out}/x_sigma8.svg ERR_LINES 1 ERR_REGEX "--points: 20000000 exceeds the limit of 100000 frequencies")
fdi_cli_test(sigma_png_without_svg RC 2 CMD plot --sigma ${_designs}/pendulum/model.toml --json --png ${_out}/x_sigma7.png
  OUTPUTS ${_out}/x_sigma7.png ERR_LINES 1 ERR_REGEX "--png needs -o FILE.svg")
