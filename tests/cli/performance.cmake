# fdi performance (included by tests/cli/CMakeLists.txt; CONTRACTS.md section 10): the measures of
# hand-written generators with known values (perf_hand_design.json: r = y1 + 0.5 y2 sees u with
# gain 1.5 and the faults with 1 and 0.5; r = 2/(s+2) (y1 - y2) is exact, |Rf_j(2j)| = 1/sqrt(2)),
# an exact design of the pendulum, a ZOH-discretized one (its internal form keeps the unstable
# plant mode), and bad input (exit 2, one line, naming the file and key).
set(_pd ${_data}/perf_hand_design.json)
fdi_cli_test(performance_hand_json RC 0 CMD performance ${_pd} ${_data}/plant.toml --json
  OUT_REGEX "\"beta\": 0\\.5,.*\"exact_d\": 0\\.0,\n *\"exact_u\": 1\\.5,.*\"fscond\": 2\\.0,\n *\"gamma_w\": 0\\.0,\n *\"gap\": null,\n *\"gap_infinite\": true,\n *\"hinf_max\": 1\\.0,.*\"name\": \"raw\".*\"exact_u\": 0\\.0,.*\"name\": \"lowpass\"")
fdi_cli_test(performance_hand_freq RC 0 CMD performance ${_pd} ${_data}/plant.toml --freq 2 --json
  OUT_REGEX "\"beta\": 0\\.70710678118654[0-9]*,.*\"name\": \"lowpass\"")
fdi_cli_test(performance_design_pendulum RC 0 CMD design ${_designs}/pendulum/model.toml -o ${_out}/perf_pendulum.json
  OUTPUTS ${_out}/perf_pendulum.json SETUP cli_perf_pendulum)
fdi_cli_test(performance_pendulum RC 0 CMD performance ${_out}/perf_pendulum.json ${_designs}/pendulum/model.toml
  OUT_REGEX "name +order +beta +gamma_w +gap +fscond +hinf_max +exact_u +exact_d\n +r1 +1 +1 +0\\.000822 +1217 +1 +1 +0 +0\n"
  REQUIRES cli_perf_pendulum)
fdi_cli_test(performance_pendulum_zoh RC 0 CMD design ${_designs}/pendulum/model.toml --ts 0.01 -o ${_out}/perf_pendulum_zoh.json
  OUTPUTS ${_out}/perf_pendulum_zoh.json SETUP cli_perf_pendulum_zoh)
fdi_cli_test(performance_pendulum_zoh_json RC 0 CMD performance ${_out}/perf_pendulum_zoh.json ${_designs}/pendulum/model.toml --json
  OUT_REGEX "\"compared_with\": \"model discretized at ts = 0\\.01 s \\(zoh\\)\".*\"message\": \"unstable \\(Ru, Rw\\)[^\n]*\".*\"stable\": false"
  REQUIRES cli_perf_pendulum_zoh)
fdi_cli_test(performance_wrong_model RC 2 CMD performance ${_pd} ${_designs}/pendulum/model.toml
  ERR_REGEX "perf_hand_design.json: faults\\[0\\]: 'f1' is not a fault of .*pendulum/model.toml" ERR_LINES 1)
fdi_cli_test(performance_bad_freq RC 2 CMD performance ${_pd} ${_data}/plant.toml --freq 1,-2
  ERR_REGEX "--freq: frequencies must be >= 0" ERR_LINES 1)
fdi_cli_test(performance_no_generators RC 2 CMD performance ${_data}/perf_no_generators.json ${_data}/plant.toml
  ERR_REGEX "perf_no_generators.json: residual_generators: the design has no residual generators to measure" ERR_LINES 1)
