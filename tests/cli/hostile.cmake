# Hostile outputs (issue 18 item 2, fdi/core/atomic_file.h): each case of hostile_outputs.py in a
# scratch directory of its own; no signal, the stated exit status, one line naming the file,
# inputs and special files untouched, no temporary file left.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(_case export_c_over_its_design thresholds_in_place input_by_other_names device_node fifo directory
                symlink_written_through stdout_dash estimate_two_outputs_one_bad arr_plot_export_one_bad)
    set(_work ${_out}/hostile/${_case})
    add_test(NAME cli_hostile_outputs_${_case}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_outputs.py $<TARGET_FILE:fdi> ${_data}
              ${_designs} ${_work} ${_case})
    set_tests_properties(cli_hostile_outputs_${_case} PROPERTIES LABELS cli TIMEOUT 60)
  endforeach()
endif()

# Non-finite results are numerical failures (exit 1 naming the cause), never rows of inf.
fdi_cli_test(simulate_unstable_plant RC 1
  CMD simulate ${_data}/unstable_plant.toml --scenario ${_data}/scenario.toml -o ${_out}/unstable.csv
  OUTPUTS ${_out}/unstable.csv
  ERR_REGEX "numerical failure: simulate: the plant is unstable and the simulation overflowed at t = 3\\.[0-9]+ s \\(pole with Re = 2[0-9][0-9]\\.[0-9]+\\)"
  ERR_LINES 1)
# A residual that overflows in a fault-free log: the log, the row, the time and the cause, exit 1
# (was "design: generators[2].threshold: must be finite", exit 2).
fdi_cli_test(thresholds_overflowing_residual RC 1
  CMD thresholds ${_data}/design.json --logs ${_data}/log_overflow.csv --ts 0.01 -o ${_out}/x_overflow.json
  OUTPUTS ${_out}/x_overflow.json
  ERR_REGEX "log_overflow.csv: decision row r1: the largest fault-free value, [0-9.e+]+ at t = 0\\.[0-9]+ s, times the margin 1\\.2 overflows double precision"
  ERR_LINES 1)
# More Monte Carlo runs than the documented limit (kMaxMonteCarloRuns): exit 2 before any run (was "out of memory").
fdi_cli_test(thresholds_runs_beyond_limit RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --runs 100000000000
      -o ${_out}/x_runs.json
  OUTPUTS ${_out}/x_runs.json ERR_REGEX "--runs: at most 1000000 Monte Carlo runs" ERR_LINES 1)
# Option numbers (issue 18 item 3): every INT/UINT/FLOAT option of fdi reads a decimal number as a
# whole (cli.cpp strict_numeric_options). CLI11 2.1 alone took --rdim 0x10 as 16 and 010 as 8 (base
# 0), 99999999999999999999 as INT64_MAX (strtoll saturates unchecked), --sdeg 0x1p3 / inf / nan.
set(_dcm ${_designs}/dc_motor/model.toml)
fdi_cli_test(option_integer_hex RC 2 CMD design ${_dcm} --rdim 0x10 -o ${_out}/x_opt_hex.json
  OUTPUTS ${_out}/x_opt_hex.json ERR_REGEX "^fdi: --rdim: not a decimal integer: '0x10'" ERR_LINES 1)
fdi_cli_test(option_integer_beyond_64_bits RC 2 CMD design ${_dcm} --rdim 99999999999999999999 -o ${_out}/x_opt_big.json
  OUTPUTS ${_out}/x_opt_big.json ERR_REGEX "^fdi: --rdim: out of range: '99999999999999999999'" ERR_LINES 1)
# A leading zero is decimal (ten, not octal eight): refused against the dimension as 10.
fdi_cli_test(option_integer_leading_zero RC 2 CMD design ${_dcm} --rdim 010 -o ${_out}/x_opt_oct.json
  OUTPUTS ${_out}/x_opt_oct.json ERR_REGEX "--rdim: 10 exceeds the dimension 2 of the left nullspace" ERR_LINES 1)
fdi_cli_test(option_float_hex RC 2 CMD design ${_dcm} --sdeg -0x1p3 -o ${_out}/x_opt_hexf.json
  OUTPUTS ${_out}/x_opt_hexf.json ERR_REGEX "^fdi: --sdeg: not a decimal number: '-0x1p3'" ERR_LINES 1)
fdi_cli_test(option_float_nan RC 2 CMD design ${_dcm} --fdtol nan -o ${_out}/x_opt_nan.json
  OUTPUTS ${_out}/x_opt_nan.json ERR_REGEX "^fdi: --fdtol: not a decimal number: 'nan'" ERR_LINES 1)
# inf and a decimal overflow are left to the option's own check (--sdeg: finite; was exit 1 for -1e999).
fdi_cli_test(option_float_overflow RC 2 CMD design ${_dcm} --sdeg -1e999 -o ${_out}/x_opt_inf.json
  OUTPUTS ${_out}/x_opt_inf.json ERR_REGEX "^fdi: --sdeg: must be a finite stability degree: '-1e999'" ERR_LINES 1)
# --sdeg 0 was silently the default (0 stands for "not given").
fdi_cli_test(option_sdeg_zero RC 2 CMD design ${_dcm} --sdeg 0 -o ${_out}/x_opt_sdeg0.json
  OUTPUTS ${_out}/x_opt_sdeg0.json ERR_REGEX "^fdi: --sdeg: 0 is not a stability degree" ERR_LINES 1)
# --poles 1e308 printed its 309 digits.
fdi_cli_test(option_poles_huge RC 2 CMD design ${_dcm} --poles 1e308 -o ${_out}/x_opt_poles.json
  OUTPUTS ${_out}/x_opt_poles.json ERR_REGEX "^fdi: --poles: 1e\\+308 is not stable" ERR_LINES 1)
# --method approximate --rdim above the rows of the nullspace silently used all rows.
fdi_cli_test(option_approximate_rdim_above_rows RC 2
  CMD design ${_designs}/wheel_drive/model.toml --method approximate --rdim 1000000000 -o ${_out}/x_opt_ardim.json
  OUTPUTS ${_out}/x_opt_ardim.json ERR_REGEX "--rdim: 1000000000 exceeds the 2 rows of the nullspace \\(at most 2 residual outputs\\)"
  ERR_LINES 1)
# (An unbalanced bracket would join the next arguments to a CMake list element: "." stands for it.)
# Option ranges (issue 18; cli.cpp kOptionRanges, docs/limits.md): a numeric option whose command had
# no check of its own for inf, a negative or zero value, or a sentinel ("not given") value refuses it
# when given, naming the option and the value. Before: exit 0 or 1 as stated per case.
set(_wdm ${_designs}/wheel_drive/model.toml)
# --fdtol inf: exit 1 "not detectable"; --fdtol -1 silently the default.
fdi_cli_test(option_range_fdtol_inf RC 2 CMD design ${_dcm} --fdtol inf -o ${_out}/x_rng_fdtol.json
  OUTPUTS ${_out}/x_rng_fdtol.json ERR_REGEX "^fdi: --fdtol: must be in .0, 1\\) \\(0: the default 1e-4\\): 'inf'" ERR_LINES 1)
fdi_cli_test(option_range_fdgaintol_negative RC 2 CMD signatures ${_dcm} --fdgaintol -1
  ERR_REGEX "^fdi: --fdgaintol: must be in \\[0, 1\\] \\(0: the default 0\\.01\\): '-1'" ERR_LINES 1)
# --prewarp inf / -1: exit 0 (ignored, or no prewarping).
fdi_cli_test(option_range_prewarp_inf RC 2 CMD design ${_dcm} --ts 0.01 --method tustin --prewarp inf -o ${_out}/x_rng_pw.json
  OUTPUTS ${_out}/x_rng_pw.json ERR_REGEX "^fdi: --prewarp: must be a finite frequency >= 0 \\[rad/s\\] \\(0: no prewarping\\): 'inf'"
  ERR_LINES 1)
# --ts inf: "ExportOptions::ts: must be >= 0" (not the option's name).
fdi_cli_test(option_range_design_ts_inf RC 2 CMD design ${_dcm} --ts inf -o ${_out}/x_rng_ts.json
  OUTPUTS ${_out}/x_rng_ts.json ERR_REGEX "^fdi: --ts: must be a finite sample time >= 0 \\[s\\] \\(0: no discretization\\): 'inf'"
  ERR_LINES 1)
# --rdim 0 and --gamma-level 0 silently meant "not given"; --gamma-max 0 too, and inf meant no bound.
fdi_cli_test(option_range_rdim_zero RC 2 CMD design ${_dcm} --rdim 0 -o ${_out}/x_rng_rdim.json
  OUTPUTS ${_out}/x_rng_rdim.json ERR_REGEX "^fdi: --rdim: must be at least 1 \\(the number of residual outputs\\): '0'" ERR_LINES 1)
fdi_cli_test(option_range_gamma_level_zero RC 2 CMD design ${_wdm} --method approximate --gamma-level 0 -o ${_out}/x_rng_gl.json
  OUTPUTS ${_out}/x_rng_gl.json ERR_REGEX "^fdi: --gamma-level: must be a finite noise level > 0 .*: '0'" ERR_LINES 1)
fdi_cli_test(option_range_gamma_max_zero RC 2 CMD design ${_wdm} --method robust-lmi --gamma-max 0 -o ${_out}/x_rng_gm.json
  OUTPUTS ${_out}/x_rng_gm.json ERR_REGEX "^fdi: --gamma-max: must be a finite number > 0: '0'" ERR_LINES 1)
fdi_cli_test(option_range_gamma_max_inf RC 2 CMD design ${_wdm} --method robust-lmi --gamma-max inf -o ${_out}/x_rng_gmi.json
  OUTPUTS ${_out}/x_rng_gmi.json ERR_REGEX "^fdi: --gamma-max: must be a finite number > 0: 'inf'" ERR_LINES 1)
# reconstruct --margin inf: exit 1 "internal error: follow_path: start outside the domain"; --slack inf: exit 0.
fdi_cli_test(option_range_reconstruct_margin_inf RC 2 CMD reconstruct ${_designs}/pendulum/model.toml --margin inf -o ${_out}/x_rng_rm.json
  OUTPUTS ${_out}/x_rng_rm.json ERR_REGEX "^fdi: --margin: must be a finite number >= 0 \\(0: P > 0\\): 'inf'" ERR_LINES 1)
fdi_cli_test(option_range_reconstruct_slack_inf RC 2 CMD reconstruct ${_designs}/pendulum/model.toml --slack inf -o ${_out}/x_rng_rs.json
  OUTPUTS ${_out}/x_rng_rs.json ERR_REGEX "^fdi: --slack: must be a finite number > 0: 'inf'" ERR_LINES 1)
# thresholds --hold -1 / --ts -1: exit 0 with the design's hold time / the scenario's sample time (-1 and
# <= 0 stood for "not given").
fdi_cli_test(option_range_thresholds_hold_negative RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --hold -1 -o ${_out}/x_rng_th.json
  OUTPUTS ${_out}/x_rng_th.json ERR_REGEX "^fdi: --hold: must be a finite number of seconds >= 0: '-1'" ERR_LINES 1)
fdi_cli_test(option_range_thresholds_ts_negative RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --ts -1 -o ${_out}/x_rng_tt.json
  OUTPUTS ${_out}/x_rng_tt.json ERR_REGEX "^fdi: --ts: must be a finite sample time > 0 \\[s\\]: '-1'" ERR_LINES 1)
# plot --width inf: exit 0, an SVG of width inf.
fdi_cli_test(option_range_plot_width_inf RC 2 CMD plot --sigma ${_designs}/pendulum/model.toml --width inf -o ${_out}/x_rng_pl.svg
  OUTPUTS ${_out}/x_rng_pl.svg ERR_REGEX "^fdi: --width: must be a width in \\(0, 100000. pixels: 'inf'" ERR_LINES 1)
# arr --skip -1: silently the filter's settling time; rfsm --bandwidth inf: exit 0.
fdi_cli_test(option_range_arr_skip_negative RC 2 CMD arr ${_wdm} --export ${_out}/x_rng_arr.json --ts 0.001 --skip -1
  OUTPUTS ${_out}/x_rng_arr.json ERR_REGEX "^fdi: --skip: must be a finite number of seconds >= 0: '-1'" ERR_LINES 1)
fdi_cli_test(option_range_rfsm_bandwidth_inf RC 2 CMD rfsm ${_dcm} --bandwidth inf
  ERR_REGEX "^fdi: --bandwidth: must be a finite frequency > 0 \\[rad/s\\]: 'inf'" ERR_LINES 1)
# evaluate --grace -1: exit 0 (a negative grace window).
fdi_cli_test(option_range_evaluate_grace_negative RC 2
  CMD evaluate ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --grace -1
  ERR_REGEX "^fdi: --grace: must be a finite number of seconds >= 0: '-1'" ERR_LINES 1)
# fdi select --sdeg 0 silently meant the default and -inf was accepted (fdi design refused both):
# the same rule through the select path.
fdi_cli_test(option_select_sdeg_zero RC 2 CMD select ${_dcm} --sdeg 0 -o ${_out}/x_sel_sdeg0.json
  OUTPUTS ${_out}/x_sel_sdeg0.json ERR_REGEX "^fdi: --sdeg: 0 is not a stability degree" ERR_LINES 1)
fdi_cli_test(option_select_sdeg_minus_inf RC 2 CMD select ${_dcm} --sdeg -inf -o ${_out}/x_sel_sdegi.json
  OUTPUTS ${_out}/x_sel_sdegi.json ERR_REGEX "^fdi: --sdeg: must be a finite stability degree: '-inf'" ERR_LINES 1)
# simulate --seed -1: exit 0 with the scenario's seed (a negative seed stood for "not given").
fdi_cli_test(option_range_simulate_seed_negative RC 2
  CMD simulate ${_data}/plant.toml --scenario ${_data}/scenario.toml --seed -1 -o ${_out}/x_rng_seed.csv
  OUTPUTS ${_out}/x_rng_seed.csv ERR_REGEX "^fdi: --seed: must be >= 0 \\(absent: the scenario's seed\\): '-1'" ERR_LINES 1)
# --method approximate --spec (the bank): --rdim above the rows of a row's nullspace silently meant all
# of that row's rows (the one-filter path and the exact bank refused it). approx_wheel_spec.json: rows 1
# and 2 have one nullspace row, row 3 two.
fdi_cli_test(option_approximate_bank_rdim_above_rows RC 2
  CMD design ${_wdm} --method approximate --spec ${_data}/approx_wheel_spec.json --rdim 2 -o ${_out}/x_opt_bank_rdim.json
  OUTPUTS ${_out}/x_opt_bank_rdim.json
  ERR_REGEX "model.toml: --rdim: 2 exceeds the 1 rows of the nullspace of row 1 \\(at most 1 residual outputs\\)" ERR_LINES 1)
# pipeline --threads 0: silently one thread (max(1, T)) and the whole pipeline ran.
fdi_cli_test(option_range_pipeline_threads_zero RC 2
  CMD pipeline ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml --threads 0 -o ${_out}/x_rng_pipe
  OUTPUTS ${_out}/x_rng_pipe ERR_REGEX "^fdi: --threads: must be >= 1 \\(as fdi select and fdi evaluate\\): '0'" ERR_LINES 1)
# arr --skip 1e300 / --ts 1e-300 / --bandwidth 1e-300: an out-of-range float-to-int cast of the samples
# to skip (undefined behaviour), then "arr.skip_samples: must be >= 0" naming no option.
fdi_cli_test(option_range_arr_skip_huge RC 2 CMD arr ${_wdm} --export ${_out}/x_rng_arrs.json --ts 0.001 --skip 1e300
  OUTPUTS ${_out}/x_rng_arrs.json ERR_REGEX "^fdi: --skip: 1e\\+300 s is more than 1e9 samples of the sample time --ts 0\\.001 s"
  ERR_LINES 1)
fdi_cli_test(option_range_arr_ts_tiny RC 2 CMD arr ${_wdm} --export ${_out}/x_rng_arrt.json --ts 1e-300
  OUTPUTS ${_out}/x_rng_arrt.json
  ERR_REGEX "^fdi: --bandwidth: the filter's settling time 5 \\(order\\+1\\)/w = 0\\.3 s at 50 rad/s is more than 1e9 samples of the sample time --ts 1e-300 s"
  ERR_LINES 1)
fdi_cli_test(option_range_arr_bandwidth_tiny RC 2 CMD arr ${_wdm} --export ${_out}/x_rng_arrb.json --ts 0.001 --bandwidth 1e-300
  OUTPUTS ${_out}/x_rng_arrb.json
  ERR_REGEX "^fdi: --bandwidth: the filter's settling time 5 \\(order\\+1\\)/w = 1\\.5e\\+301 s at 1e-300 rad/s is more than 1e9 samples of the sample time --ts 0\\.001 s"
  ERR_LINES 1)
# pipeline --seed 9223372036854775000: select and thresholds ran, then evaluate refused seed + 1000
# (a seed never given); in double the value rounds to INT64_MAX - 1000, so the bound is integer.
fdi_cli_test(option_range_pipeline_seed_huge RC 2
  CMD pipeline ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml --seed 9223372036854775000 -o ${_out}/x_rng_pseed
  OUTPUTS ${_out}/x_rng_pseed
  ERR_REGEX "^fdi: --seed: must be in \\[0, INT64_MAX - 1000 = 9223372036854774807\\] .*: '9223372036854775000'" ERR_LINES 1)
# thresholds --ts 1e-12: every run, then "design: decision.hold_time: more than 1e9 samples" (no option).
fdi_cli_test(option_range_thresholds_ts_tiny RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --ts 1e-12 -o ${_out}/x_rng_tts.json
  OUTPUTS ${_out}/x_rng_tts.json
  ERR_REGEX "^fdi: --ts: decision\\.hold_time 0\\.05 s is more than 1e9 samples of the sample time 1e-12 s" ERR_LINES 1)
# thresholds --skip 10 on a 10 s scenario: exit 0, every threshold 0 (no sample scored), a warning.
fdi_cli_test(option_range_thresholds_skip_duration RC 2
  CMD thresholds ${_data}/design.json ${_data}/plant.toml --scenario ${_data}/scenario.toml --skip 10 --runs 3 -o ${_out}/x_rng_tsk.json
  OUTPUTS ${_out}/x_rng_tsk.json
  ERR_REGEX "^fdi: --skip: 10 s is not below the scenario's duration 10 s \\(no sample of a run would be scored\\)" ERR_LINES 1)
# design --method approximate --gamma-level 1e170 (wheel_drive): the scaled generator's sums of squares
# overflowed, NaN reached DGEEV: exit 1 "internal error: dgeev: illegal argument 5" after LAPACK's
# XERBLA lines (1.4e154 .. 1e160: "below FDtol"). Now a numerical failure naming the overflow and the
# bound sqrt(DBL_MAX / (order + inputs + outputs)), one line, no output.
fdi_cli_test(option_gamma_level_overflow RC 1
  CMD design ${_wdm} --method approximate --gamma-level 1e170 -o ${_out}/x_gl_overflow.json
  OUTPUTS ${_out}/x_gl_overflow.json
  ERR_REGEX "^fdi: numerical failure: .*model.toml: --method approximate: no approximate detection filter: gamma_level 1e\\+170: the scaled generator overflows: its largest gain or entry, 1e\\+170, exceeds sqrt\\(DBL_MAX / 9\\) = 4\\.46927e\\+153"
  ERR_LINES 1)
# arr --bandwidth 1e300: exit 1 "ArrEvaluator: ... arr.svf: not finite" (w^n overflowed). A bandwidth at
# or above the Nyquist frequency pi/ts of the sample time (--ts, the model's or the log's) is refused.
fdi_cli_test(option_arr_bandwidth_above_nyquist RC 2
  CMD arr ${_wdm} --export ${_out}/x_arr_bw.json --ts 0.001 --bandwidth 1e300
  OUTPUTS ${_out}/x_arr_bw.json
  ERR_REGEX "^fdi: --bandwidth: must be below the Nyquist frequency pi/ts = 3141\\.59 rad/s of the sample time --ts 0\\.001 s: '1e\\+300'"
  ERR_LINES 1)
fdi_cli_test(option_arr_log_bandwidth_above_nyquist RC 2
  CMD arr ${_designs}/dc_motor/parity.toml ${_out}/dc_parity.csv --bandwidth 4000 -o ${_out}/x_arr_bw.csv
  OUTPUTS ${_out}/x_arr_bw.csv REQUIRES cli_dc_parity_log
  ERR_REGEX "^fdi: --bandwidth: must be below the Nyquist frequency pi/ts = 3141\\.59 rad/s of the log's sample time 0\\.001 s: '4000'"
  ERR_LINES 1)
fdi_cli_test(option_rfsm_log_bandwidth_above_nyquist RC 2
  CMD rfsm ${_designs}/dc_motor/parity.toml --log ${_out}/dc_parity.csv --bandwidth 1e300
  REQUIRES cli_dc_parity_log
  ERR_REGEX "^fdi: --bandwidth: must be below the Nyquist frequency pi/ts = 3141\\.59 rad/s of the log's sample time 0\\.001 s: '1e\\+300'"
  ERR_LINES 1)
# select --budget 2000000000 ran 2e9 DIRECT-L evaluations per candidate: the evaluations of one
# candidate (--budget, --polish, --tune-budget) are at most 10^6 each, refused before any work.
fdi_cli_test(option_select_budget_beyond_limit RC 2 CMD select ${_dcm} --budget 2000000000 -o ${_out}/x_sel_budget.json
  OUTPUTS ${_out}/x_sel_budget.json
  ERR_REGEX "^fdi: --budget: at most 1000000 evaluations per candidate \\(the documented limit\\), asked for 2000000000" ERR_LINES 1)
fdi_cli_test(option_select_tune_budget_beyond_limit RC 2 CMD select ${_dcm} --tune-budget 1000001 -o ${_out}/x_sel_tune.json
  OUTPUTS ${_out}/x_sel_tune.json
  ERR_REGEX "^fdi: --tune-budget: at most 1000000 evaluations per candidate \\(the documented limit\\), asked for 1000001" ERR_LINES 1)
# pipeline --runs 500001: select ran, then thresholds refused its 2N runs; now refused before any step.
fdi_cli_test(option_pipeline_runs_beyond_limit RC 2
  CMD pipeline ${_designs}/vehicle/model.toml --scenario ${_designs}/vehicle/scenario.toml --runs 500001 -o ${_out}/x_pipe_runs
  OUTPUTS ${_out}/x_pipe_runs
  ERR_REGEX "^fdi: --runs: at most 500000 \\(the thresholds step runs 2N of at most 1000000 Monte Carlo runs\\), asked for 500001"
  ERR_LINES 1)
