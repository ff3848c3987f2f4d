# gyro-report: the offline report generator. Reads run logs (or given
# per-round coefficients), fits, aggregates, and prints the paper's tables;
# writes the JSON report of docs/formats.md, CSV and Markdown, the
# paper's figures (PNG/SVG/PDF) and a self-contained HTML report.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
# Every JSON gyro-report reads and writes (Debian nlohmann-json3-dev): typed
# access, errors naming the key, documents built as one structure.
find_package(nlohmann_json 3 REQUIRED)

# Figures: plplot's C++ binding and its cairo drivers (Debian libplplot-dev,
# plplot-driver-cairo); see docs/report.md for the choice.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

# Everything but the command line: the inputs, the outputs, the figures, the
# subcommands. Unit-tested in tests/report; main.cpp only wires it.
add_library(gyro_report_core STATIC
  allan_column.cpp
  allan_command.cpp
  allan_fit_window.cpp
  allan_sampling_text.cpp
  allan_imu.cpp
  allan_json.cpp
  allan_plot.cpp
  allan_term_text.cpp
  allan_text.cpp
  cli_subcommand.cpp
  escape.cpp
  html.cpp
  inputs.cpp
  json_input.cpp
  json_output.cpp
  outputs.cpp
  paper_figures.cpp
  plot_renderer.cpp
  rate_noise_fit.cpp
  recommend_command.cpp
  replay_protocol_command.cpp
  report_command.cpp
  svg_markup.cpp
  temp_command.cpp)
target_include_directories(gyro_report_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gyro_report_core PUBLIC gyro::gyro gyro_apps_common CLI11::CLI11 fmt::fmt
                                       nlohmann_json::nlohmann_json PRIVATE PkgConfig::PLPLOT)
gyro_target_warnings(gyro_report_core)

add_executable(gyro-report main.cpp)
target_link_libraries(gyro-report PRIVATE gyro_report_core)
gyro_target_warnings(gyro-report)

if(GYRO_INSTALL)
  install(TARGETS gyro-report RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
