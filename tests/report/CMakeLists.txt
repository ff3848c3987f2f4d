# tests/report: the analysis chain's slow unit check and gyro-report's
# process-level tests.

# The fit's 1e8-point accuracy check: a unit test, but a binary of its own so
# that it can carry the "slow" label (several seconds under ASan; ~0.3 s
# optimised). The dev preset runs it; the asan preset skips it.
add_executable(test_fit_large ${CMAKE_CURRENT_SOURCE_DIR}/fit_large.cpp)
target_link_libraries(test_fit_large PRIVATE gyro::gyro GTest::gtest_main)
gyro_target_warnings(test_fit_large)
add_test(NAME FitLarge.HundredMillionStreamedPointsMatchClosedForm COMMAND test_fit_large)
set_tests_properties(FitLarge.HundredMillionStreamedPointsMatchClosedForm PROPERTIES LABELS slow TIMEOUT 600)

# Process-level tests of gyro-report: the built program run on the fixtures
# in tests/fixtures/ (made by tests/fixtures/generate.py, expected values
# computed there with exact rational arithmetic). One ctest test per case;
# check_report.py holds the cases.
if(NOT TARGET gyro-report)
  message(STATUS "tests/report: gyro-report is not built (GYRO_BUILD_APPS=OFF): its process tests are skipped")
  return()
endif()

# Unit tests of gyro_report_core (apps/gyro-report), label unit:
# - test_report_json_input: the JSON input (json_input.h) and the noise-term
#   reader: written doubles read back bit for bit, missing keys named;
# - test_report_json_output: the JSON printer's layout and exact values (json_output.h);
# - test_report_inputs: finding and fitting run logs, --rounds, the reading
#   interval (inputs.cpp);
# - test_report_outputs: the text, JSON, CSV and Markdown tables (outputs.cpp);
# - test_report_figures: the data series of the paper's figures (paper_figures.cpp).
# - test_allan_sampling_text: allan's words about the sampling (allan_sampling_text.cpp);
# - test_allan_outputs: allan's JSON layouts, figures and texts from its results
#   (allan_column.cpp, allan_json.cpp, allan_plot.cpp, allan_text.cpp);
# - test_apps_comma_list: the apps' comma-list splitter (gyro_apps/comma_list.h)
#   and --plot-format on top of it.
# All in one executable, test_report (each file's name is still a target).
gyro_add_gtest_group(test_report
  SOURCES test_report_json_input.cpp test_report_json_output.cpp test_report_inputs.cpp test_report_outputs.cpp
          test_report_figures.cpp test_apps_comma_list.cpp test_allan_sampling_text.cpp
          test_allan_outputs.cpp
  LIBS gyro_report_core)

# gyro_report_cases(<prefix> SCRIPT <file> LABELS <label>... TIMEOUT <s> [SKIP_RETURN_CODE <n>]
#                   [ARGS <arg>...] CASES <case>...)
# One ctest test <prefix>.<case> per case: the script (in this directory) run
# as `SCRIPT --exe gyro-report ARGS... case`.
function(gyro_report_cases prefix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SCRIPT;TIMEOUT;SKIP_RETURN_CODE" "LABELS;ARGS;CASES")
  if(NOT arg_SCRIPT OR NOT arg_TIMEOUT OR NOT arg_LABELS OR NOT arg_CASES)
    message(FATAL_ERROR "gyro_report_cases(${prefix}): SCRIPT, TIMEOUT, LABELS and CASES are required")
  endif()
  foreach(case IN LISTS arg_CASES)
    add_test(NAME ${prefix}.${case}
             COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${arg_SCRIPT}
                     --exe $<TARGET_FILE:gyro-report> ${arg_ARGS} ${case})
    set_tests_properties(${prefix}.${case} PROPERTIES LABELS "${arg_LABELS}" TIMEOUT ${arg_TIMEOUT})
    if(DEFINED arg_SKIP_RETURN_CODE)
      set_tests_properties(${prefix}.${case} PROPERTIES SKIP_RETURN_CODE ${arg_SKIP_RETURN_CODE})
    endif()
  endforeach()
endfunction()

gyro_report_cases(report SCRIPT check_report.py LABELS report process TIMEOUT 120
  ARGS --fixtures ${GYRO_FIXTURES_DIR}
  CASES json_campaign json_partial json_target json_file_equals_stdout truncated_warning
        rounds_paper rounds_one_condition text_tables csv_markdown stillness_flag
        error_bad_number error_missing_samples error_missing_yaw error_duplicate error_rounds_bad_number
        error_missing_path error_empty_dir error_unwritable_output usage_errors usage_error_escaped
        subcommand_comes_first help hostile_input_escaped rounds_line_cap)

# Figures (--plots, --plot-format) and the HTML report (--html): files for
# every figure and format, decoded/parsed; the page self-contained and
# rendered by headless Chromium (skipped, exit 77, when it is not installed).
gyro_report_cases(report.figures SCRIPT check_figures.py LABELS report process figures TIMEOUT 300
  SKIP_RETURN_CODE 77
  ARGS --fixtures ${GYRO_FIXTURES_DIR} --examples ${PROJECT_SOURCE_DIR}/examples/campaign
  CASES plots_all_formats plot_format_subset rounds_plots plots_unwritable large_log_streamed
        html_self_contained html_rounds_note html_chromium)

# gyro-report allan / recommend / predict: generated still recordings with
# known noise (seeded, in the script), the ADEV against NIST SP 1065's
# definition, recommend's answer against the closed form (check_allan_cli.py).
gyro_report_cases(report.allan SCRIPT check_allan_cli.py LABELS report process allan TIMEOUT 300
  CASES angle_log_terms rate_stream_terms quantisation_terms adev_definition split_at_gap plot errors
        allan_json_keys usage recommend_consistency recommend_from_allan predict help sampling_regular
        sampling_bursty_fails sampling_wide_gap_factor_refused)

# gyro-report predict / recommend --allan-json with a fitted Gauss-Markov bias
# in the file's noise_terms, and an older file without it
# (check_predict_gauss_markov.py).
gyro_report_cases(report.predict_gauss_markov SCRIPT check_predict_gauss_markov.py LABELS report process
  TIMEOUT 300
  CASES fitted_bias_enters_the_prediction rig_terms_in_a_file_give_the_rig_model old_file_without_the_keys
        bad_gauss_markov_key_is_refused help)

# gyro-report allan on recordings of other loggers (--time-column, --time-unit,
# --rate-column, --rate-unit): delimiters, time units and epochs, rate units
# and several rate columns against the deg/s file of the same samples and the
# white-noise closed form; the errors name file:line (check_recordings.py).
gyro_report_cases(report.recordings SCRIPT check_recordings.py LABELS report process allan TIMEOUT 300
  CASES semicolon tab whitespace time_ms time_us time_ns_unix_epoch rad_per_s lsb_131 three_columns
        missing_column backwards_clock non_numeric wrong_field_count options)

# gyro-report allan on an IMU stream (gyro/imu_log.h): every gyro axis, each
# term's mean over the axes, the die temperature; generated seeded files
# against the white-noise closed form (check_imu_allan.py).
gyro_report_cases(report.imu_allan SCRIPT check_imu_allan.py LABELS report process allan TIMEOUT 300
  CASES three_axes rate_column_picks no_temperature errors)

# gyro-report temp and recommend --warmup (docs/temperature.md): generated
# IMU streams of a cooling die with a known coefficient per axis
# (check_temperature.py).
gyro_report_cases(report.temperature SCRIPT check_temperature.py LABELS report process TIMEOUT 120
  CASES coefficient_per_axis small_range_warns_instead_of_a_number recommend_warmup_wait errors)

# make_recording: libgyro's sensor model, seeded, read at a logger's times
# (the shapes, filter and IMU cases below use it).
find_package(CLI11 CONFIG REQUIRED)
add_executable(report_make_recording ${CMAKE_CURRENT_SOURCE_DIR}/make_recording.cpp)
target_link_libraries(report_make_recording PRIVATE gyro::gyro CLI11::CLI11)
gyro_target_warnings(report_make_recording)
set(make_recording --make-recording $<TARGET_FILE:report_make_recording>)

# gyro-report allan on an IMU stream's accelerometer columns: their terms
# in the units users quote, the accelerometer figure, Kalibr's imu.yaml
# (check_imu_accel.py; random_walk on libgyro's sensor model).
gyro_report_cases(report.imu_accel SCRIPT check_imu_accel.py LABELS report process allan TIMEOUT 300
  ARGS ${make_recording}
  CASES accel_terms figures kalibr random_walk errors)
# Two hours of the model's samples: minutes at -O0, so not in the ASan run
# (the same code paths run there in the other imu_accel cases).
set_tests_properties(report.imu_accel.random_walk PROPERTIES LABELS "report;process;allan;slow")

# gyro-report replay-protocol: generated still rate streams (seeded, in the
# script), the replayed mean slope against predict's closed form, the SE
# against 1/sqrt(runs), gaps, errors (check_replay_protocol.py).
gyro_report_cases(report.replay_protocol SCRIPT check_replay_protocol.py LABELS report process TIMEOUT 300
  CASES mean_slope_within_2_se_of_the_closed_form standard_error_shrinks_as_one_over_sqrt_runs
        gaps_and_lost_slots_skip_windows_and_are_counted calibration_interval_off_the_step_is_an_error
        record_too_short_for_an_n_says_so figures_with_the_predict_band_from_the_recordings_fit
        irregular_timestamps_and_usage predict_defaults_to_the_recordings_own_fit
        predict_fit_takes_the_filter_as_allans foreign_csv_replays_as_the_equivalent_t_s_rate_dps_file
        bursty_recording_with_resample_replays_on_the_bins)

# gyro-report --predict: the noise model's prediction on Fig. 8/9, the text
# summary, the JSON ("prediction", equal to 'gyro-report predict --json') and
# the HTML (check_prediction.py).
gyro_report_cases(report.prediction SCRIPT check_prediction.py LABELS report process figures TIMEOUT 300
  ARGS --fixtures ${GYRO_FIXTURES_DIR} --examples ${PROJECT_SOURCE_DIR}/examples/campaign
  CASES json_matches_predict rounds_and_models text_summary figures_and_html reading_interval errors
        recommend_band)
# Each of these runs the Monte Carlo of several predictions (30-65 s under
# ASan, 5-12 s optimised): slow, so the asan preset leaves them to dev;
# `errors` and `recommend_band` take the same code under ASan in seconds.
foreach(case json_matches_predict rounds_and_models text_summary figures_and_html reading_interval)
  set_tests_properties(report.prediction.${case} PROPERTIES LABELS "report;process;figures;slow")
endforeach()

# gyro-report's outputs on examples/campaign and the paper's rounds, byte for
# byte against tests/report/golden/ (check_golden.py --update rewrites them
# after a change meant to alter them).
add_test(NAME report.golden
         COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_golden.py --exe $<TARGET_FILE:gyro-report>
                 --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(report.golden PROPERTIES LABELS "report;process" TIMEOUT 300)

# gyro-report allan --resample: a PC logger's bursty recording (a real one's
# statistics, generated seeded in the script) refused with the remedy, then
# binned, its curve and ARW against a plain-Python reference on the same
# bins; the same sensor read regularly and in bursts; yaw logs; bad S
# (check_resample.py).
gyro_report_cases(report.resample SCRIPT check_resample.py LABELS report process allan TIMEOUT 300
  CASES bursty_fails_naming_resample bursty_resampled_matches_reference fixture_pair angle_log_resampled
        nan_samples_not_counted bad_bin_lengths help)

# gyro-report allan on the shapes other loggers write, made by make_recording
# (read at the logger's times): regular, jitter, bursts, dropped runs, a clock
# stepping back; units and delimiters; three columns in bursts. The curve and
# the angle random walk against the white-noise closed form of the model's
# stated noise and a plain-Python ADEV of the same file (check_logger_shapes.py).
gyro_report_cases(report.shapes SCRIPT check_logger_shapes.py LABELS report process allan TIMEOUT 300
  ARGS ${make_recording}
  CASES regular jitter_accepted jitter_wide_warns bursts_resampled drops_split backstep_names_line
        rad_per_s_semicolon lsb_tab_ns_epoch space_ms three_columns_bursts)

# gyro-report allan on fast streams of a filtered sensor: the white term with
# the DLPF's shape when the stream's header or --bandwidth-hz states the
# filter, the unreliable mark without it (check_filter_bend.py, make_recording
# at DLPF_CFG 2..6 read every 1 ms).
gyro_report_cases(report.filter_bend SCRIPT check_filter_bend.py LABELS report process allan TIMEOUT 300
  ARGS ${make_recording}
  CASES no_filter_info bandwidth_option stream_header slow_filters gauss_markov_bias imu_means
        unfiltered_quiet errors)

# gyro-report replay-protocol on an hour of the rig's sensor model (make_recording,
# the model's defaults at DLPF_CFG 2, 1 kHz): the mean slope per N within 2 SE
# of predict --rig-model's closed form, SE x sqrt(runs) its sd on the record and
# its half (check_replay_model.py). Labelled slow: an hour of samples through
# the model is minutes under ASan, and report.replay_protocol covers the same
# code paths there.
gyro_report_cases(report.replay_model SCRIPT check_replay_model.py LABELS report process slow TIMEOUT 300
  ARGS ${make_recording}
  CASES model_defaults_mean_and_standard_error)
