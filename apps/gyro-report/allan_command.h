// gyro-report allan: the overlapping Allan deviation of still recordings and
// the IEEE 952 noise terms fitted to it (gyro/allan.h, gyro/noise_terms.h).
//
// Input files are either run logs (docs/formats.md: the yaw angle, with
// t_s giving tau0 and the gaps) or raw rate streams, CSV files with a header
// row naming t_s and rate_dps columns (other columns ignored, `#` lines
// before the header skipped, a value may be `nan`). The kind is told by the
// header row. Several files of one kind are pooled into one curve: each file
// (and each piece between gaps or NaN inside one) is a segment of its own.
// Output: a text table and the fitted terms on stdout, `--json FILE|-` with
// the curve and the terms (the names of gyro::describe()), `--plot FILE` a
// log-log figure through the report's plplot renderer (plot_renderer.h).
#pragma once

#include "gyro_apps/subcommand.h"

namespace gyro::report {

/// Adds `allan` to `parent` as a subcommand with its options and --help.
/// Once `parent` has parsed a command line that chose it, run() runs it and
/// returns the exit code: exit_code::ok, failed (bad input, the message on
/// stderr naming the file) or usage (an option value it refuses).
apps::Subcommand add_allan_command(CLI::App& parent);

}  // namespace gyro::report
