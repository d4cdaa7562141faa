# fdi design --spec ... --minimal-bank (issue 17 item 3, CONTRACTS.md section 9): the global minimal
# realization of the bank. The Yuan et al. plant (data/yuan: the model, its 18 weak signatures and
# FaultDetectionTools.jl's published values): 18 generators at poles -5 whose orders sum to 32, a
# global minimal realization of order 6, checked against the published values and, independently,
# by SciPy's Hankel singular values of the separate generators (check_minimal_bank.py).
set(_yuan ${_data}/yuan)
fdi_cli_test(minimal_bank_yuan_text RC 0
  CMD design ${_yuan}/model.toml --spec ${_yuan}/spec.json --sdeg -5 --minimal-bank -o ${_out}/yuan_minimal_text.json
  OUTPUTS ${_out}/yuan_minimal_text.json
  OUT_REGEX "wrote .*yuan_minimal_text.json: 18 generator\\(s\\).*  minimal bank: order 6 \\(the generators' orders sum to 32\\). transfer matrices equal to [0-9.e+-]+ relative at 5 points, 6 controllable and 6 observable states")
fdi_cli_test(minimal_bank_needs_a_bank RC 2
  CMD design ${_yuan}/model.toml --minimal-bank -o ${_out}/yuan_minimal_nobank.json
  OUTPUTS ${_out}/yuan_minimal_nobank.json ERR_LINES 1 ERR_REGEX "--minimal-bank: a bank needs --spec or --all")
fdi_cli_test(minimal_bank_nullspace_only RC 2
  CMD design ${_yuan}/model.toml --spec ${_yuan}/spec.json --method parity --ts 0.1 --minimal-bank -o ${_out}/yuan_minimal_parity.json
  OUTPUTS ${_out}/yuan_minimal_parity.json ERR_LINES 1 ERR_REGEX "--minimal-bank: only with --method nullspace \\(found 'parity'\\)")
if(EXISTS /usr/bin/python3)
  add_test(NAME cli_minimal_bank_yuan_reference
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_minimal_bank.py $<TARGET_FILE:fdi> ${_yuan}/model.toml
            ${_yuan}/spec.json ${_yuan}/reference.json ${_out}/yuan_bank.json ${_out}/yuan_minimal.json)
  set_tests_properties(cli_minimal_bank_yuan_reference PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
# The exported minimal bank (one shared realization of order 6) replays like the 18 separate
# generators: residuals to 1e-9, the same events, through fdi replay and the C ABI.
if(Python3_Interpreter_FOUND AND TARGET fdi_runtime_example)
  add_test(NAME cli_minimal_bank_yuan_replay
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_minimal_bank_replay.py $<TARGET_FILE:fdi>
            $<TARGET_FILE:fdi_runtime_example> ${_yuan}/model.toml ${_yuan}/spec.json ${_yuan}/scenario.toml
            ${_out}/minimal_bank)
  set_tests_properties(cli_minimal_bank_yuan_replay PROPERTIES LABELS cli)
endif()
