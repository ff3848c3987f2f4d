// gyro-report allan --json: the document of docs/allan.md, one curve's
// layout (its members at the top) or, with several rate columns, what they
// share at the top and one object per column under "columns".
//
//   std::string doc = allan_json(files, pooled, results, options, "decade20");
//   write_output(json_path, doc);
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "allan_column.h"
#include "gyro/allan.h"

namespace gyro::report {

/// The --json document of `results` (at least one), read from `files` into
/// `p` with `opt` and the --taus word `taus`: one curve: files, input,
/// tau0_s, samples_used, split, notes, sampling, resample, taus, confidence,
/// curve, noise_terms, noise_terms_labelled, fit (and temperature for an
/// IMU stream). Several: the shared members at the top, "rate_columns"
/// (their order), "columns" (each column's members of the one-curve layout
/// by its name) and, for an IMU stream, the means over the gyro and the
/// accelerometer axes. Doubles are written to round-trip (json_output.h).
[[nodiscard]] std::string allan_json(const std::vector<std::string>& files, const PooledSeries& p,
                                     const std::vector<ColumnResult>& results, const AllanOptions& opt,
                                     std::string_view taus);

}  // namespace gyro::report
