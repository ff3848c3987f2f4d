# gyro-report: the offline report generator. Reads run logs (or given
# per-round coefficients), fits, aggregates, and prints the paper's tables;
# writes the JSON contract of DESIGN.md section 3, CSV and Markdown.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

add_executable(gyro-report main.cpp inputs.cpp outputs.cpp)
target_link_libraries(gyro-report PRIVATE gyro::gyro CLI11::CLI11 fmt::fmt)
gyro_target_warnings(gyro-report)

install(TARGETS gyro-report RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
