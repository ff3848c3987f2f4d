// gyro/rounds_reader.h: per-round drift coefficients given as a CSV table
// (gyro-report --rounds FILE.csv), for when the run logs are not at hand,
// e.g. the paper's published rounds. One row per round:
//
//   # the paper's rounds
//   samples,round,intercept_deg,slope_deg_per_s,r2
//   10,1,-0.125,0.0198,0.93
//
// The columns may come in any order and others are ignored; `#` comment
// lines and blank lines are skipped anywhere; the first other line is the
// header row. Fields are split at commas by the project's one CSV splitter
// (the one the log, rate-stream and recording readers use) and trimmed of
// blanks. Every error names file:line and what was expected.
//
//   auto runs = gyro::read_rounds("rounds.csv");
//   if (!runs) return fail(runs.error().message);
//   for (const gyro::RunFit& r : *runs) use(r.samples, r.round, r.slope_dps);
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/result.h"

namespace gyro {

/// Reads the rounds table at `path`. Each RunFit has samples and round
/// (integers >= 1), intercept_deg, slope_dps and r2 (finite numbers), no
/// points, and source "PATH:LINE" (its row). Errors: io_error "PATH: cannot
/// open" or "PATH: read failed"; missing_metadata for a header row without
/// one of the five columns; parse_error for no header row, a row with
/// another number of fields than the header, or a field that is not what its
/// column needs; too_few_points for no rows after the header. Each message
/// starts "PATH:LINE: " where a line is at fault.
Result<std::vector<RunFit>> read_rounds(const std::filesystem::path& path);

/// The same from `in` (which must be open); `name` is how messages and
/// sources call the input. Reads `in` to its end (or to the first error).
Result<std::vector<RunFit>> read_rounds(std::istream& in, const std::string& name);

}  // namespace gyro
