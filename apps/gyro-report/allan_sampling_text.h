// gyro-report allan's words about the input's sampling: how the time steps
// split the series, what to type for irregular timestamps or too short a
// record, the bins --resample made, and the JSON of both statistics.
//
//   if (stats.outside_window > 0) text += split_reason(stats) + "\n";
//   std::fputs(short_data_help(stats).c_str(), stderr);
//   json["sampling"] = sampling_json(stats);
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gyro/resample.h"
#include "gyro/sampling.h"

namespace gyro::report {

/// How the time steps split the series (`s`, at its gap factor): one line,
/// no newline.
std::string split_reason(const SamplingStats& s);

/// The --resample S to suggest: the first 1, 2, 5 x 10^k at least 1.5 times
/// the 99th percentile step; NaN without steps.
double suggested_bin_s(const SamplingStats& s);

/// More than 1 % of the steps outside the gap window and the longest
/// segment under a tenth of the timestamps: irregular steps decide how far
/// the curve goes.
bool fragmented(const SamplingStats& s);

/// What to type for irregular timestamps: one line, no newline.
std::string irregular_remedy(const SamplingStats& s);

/// Why the segments are too short and what to do: "reason" and "remedy"
/// lines, each with the program's prefix and a newline.
std::string short_data_help(const SamplingStats& s);

/// The bins --resample made: one line, no newline.
std::string resample_line(const ResampleStats& r);

/// Why resampled data is still too short and what to do: "reason" and
/// "remedy" lines, as short_data_help.
std::string short_resampled_help(const ResampleStats& r, const SamplingStats& s);

/// The JSON's "resample" object.
nlohmann::ordered_json resample_json(const ResampleStats& r);

/// The JSON's "sampling" object.
nlohmann::ordered_json sampling_json(const SamplingStats& s);

}  // namespace gyro::report
