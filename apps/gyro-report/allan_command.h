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
// log-log figure through the report's plplot renderer (figures.h).
#pragma once

namespace gyro::report {

/// Runs `gyro-report allan ...`: argv[0] is "allan", the rest its options.
/// Returns the exit code: 0 success, 1 bad input (message on stderr naming
/// the file), 2 usage error.
int run_allan(int argc, char** argv);

}  // namespace gyro::report
