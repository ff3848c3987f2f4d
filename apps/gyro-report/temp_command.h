// gyro-report temp: each gyro axis's rate against the die temperature of an
// IMU stream (gyro/temperature_fit.h does the fit; this file wires it to
// the command line, the text table and the JSON).
#pragma once

#include "gyro_apps/subcommand.h"

namespace gyro::report {

/// Adds `temp` to `parent` with its options and --help; run() returns
/// exit_code::ok, failed (bad input, the message on stderr) or usage.
apps::Subcommand add_temp_command(CLI::App& parent);

}  // namespace gyro::report
