// Small helpers shared by gyro-report's subcommands (`allan`, `recommend`,
// `predict`): JSON numbers, the command line's exit code, and the reader of the noise terms an
// `allan --json` run wrote.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <string_view>

#include "escape.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"
#include "gyro_apps/exit_code.h"

namespace gyro::report {

/// Parses a command line (the main command's or a subcommand's). Returns -1
/// when the command should run, else its exit code: exit_code::ok after
/// --help / --help-all, exit_code::usage after a parse error (CLI11 has printed
/// the message either way).
int parse_command_line(CLI::App& app, int argc, char** argv);

/// A JSON number in shortest round-trip form; `null` for NaN or infinity.
std::string json_number(double v);

/// Reads the IEEE 952 terms from the `"noise_terms"` object of a JSON file
/// that `gyro-report allan --json` wrote (keys quantization_deg,
/// angle_random_walk_dps_per_sqrt_hz, bias_instability_dps,
/// rate_random_walk_dps_per_sqrt_s, rate_ramp_dps2; other keys are ignored).
/// Every one of the five must be there as a non-negative number (0 for a
/// term the fit did not resolve, as allan writes it). io_error naming the
/// file when it cannot be read; parse_error naming the file, and the key as
/// a JSON pointer (/noise_terms/KEY), when it is not JSON, has no
/// "noise_terms" object, or a key is missing, not a number (null included)
/// or negative.
Result<NoiseTerms> read_allan_json_terms(const std::filesystem::path& path);

}  // namespace gyro::report
