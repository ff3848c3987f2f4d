// The IEEE 952 noise terms of rate recordings already read, fitted as
// `gyro-report allan FILE... --json` fits them with its defaults (one rate
// column; optionally its --resample S): the overlapping Allan deviation
// (gyro/allan.h, 20 taus per decade, gap factor 1.5, one-sigma intervals,
// the EDF's noise type from the curve) and fit_noise_terms (gyro/noise_terms.h,
// all five terms, the sensor's filter taken as allan takes it,
// allan_fit_window.h). `replay-protocol --predict` uses it for
// the prediction from the recording's own noise, so that its terms are those
// `--allan-json` of allan's JSON of the same files would give.
//
//   std::vector<RateRecording> files(1);  // gyro/still_series.h
//   files[0].t_s = ...; files[0].rate_dps = ...; files[0].interval_us = 1000;
//   auto fit = fit_rate_noise(files, std::nullopt, FitFilter{}, "still.csv");
//   if (fit) use(fit->terms.angle_random_walk_dps_rthz);
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "allan_fit_window.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"
#include "gyro/still_series.h"

namespace gyro::report {

/// The terms allan fits to `files` pooled as allan pools rate streams
/// (gyro/still_series.h's pool_rate_recordings: each file a segment of its
/// own; see the file comment). Without `resample_s`: tau0 is the median step of
/// the files' timestamps, or the files' common `# interval_us` when they
/// all state the same one and it agrees with the median within 0.1 %; a
/// step outside [tau0/1.5, tau0*1.5] splits the series. With `resample_s`
/// (> 0): the rates averaged into bins of S seconds (gyro/resample.h; an
/// empty bin splits the series), tau0 = S. The fit treats the files'
/// `filter` as allan does (fit_options_for_filter(): the white term shaped
/// by it on the rates read every tau0, the taus below its bend left out on
/// bins). Fails with too_few_points or
/// invalid_argument, the message starting with `what` (the files, for the
/// user): fewer than 2 increasing timestamps, no tau in the longest segment,
/// a curve too short for the fit.
Result<NoiseFit> fit_rate_noise(std::span<const RateRecording> files, std::optional<double> resample_s,
                                const FitFilter& filter, std::string_view what);

}  // namespace gyro::report
