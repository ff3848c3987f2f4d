// allan's sampling texts (see allan_sampling_text.h).
#include "allan_sampling_text.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace gyro::report {

/// How the time steps split the series (`s`, at its gap factor): one line.
std::string split_reason(const SamplingStats& s) {
  return fmt::format(
      "the time steps split the series into {} segments, the longest {:.6g} s ({} samples): {:.1f} % of the "
      "steps are outside the gap window [{:.6g}, {:.6g}] s (gap factor {:.6g})",
      s.segments, s.longest_segment_s, s.longest_segment_samples, 100.0 * s.outside_share, s.window_low_s,
      s.window_high_s, s.gap_factor);
}

/// The --resample S to suggest: the first 1, 2, 5 x 10^k at least 1.5 times
/// the 99th percentile step (the longest step of the logger's regular
/// pattern, with a margin), so that only the rarer, longer pauses can leave
/// a bin empty. NaN without steps.
double suggested_bin_s(const SamplingStats& s) {
  const double want = 1.5 * s.p99_step_s;
  if (!(want > 0.0) || !std::isfinite(want)) return std::numeric_limits<double>::quiet_NaN();
  const double decade = std::pow(10.0, std::floor(std::log10(want)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= want * (1.0 - 1e-9)) return m * decade;
  }
  return 10.0 * decade;
}

/// More than 1 % of the steps outside the gap window, and the longest
/// segment holds less than a tenth of the timestamps: irregular steps, not a
/// few lost slots or pauses, decide how far the curve goes.
bool fragmented(const SamplingStats& s) {
  return s.outside_share > 0.01 && s.longest_segment_samples * 10 < s.timestamps;
}

/// What to type for irregular timestamps: one line.
std::string irregular_remedy(const SamplingStats& s) {
  const double bin = suggested_bin_s(s);
  const std::string bins = std::isfinite(bin) ? fmt::format("{:.3g}", bin) : std::string("S");
  return fmt::format(
      "bin the data to a uniform grid with '--resample {}' (bins of {} s, at least 1.5 times the 99th "
      "percentile step of {:.6g} s; docs/allan.md says when binning is sound), or record with 'gyro-capture "
      "stream', which numbers every slot",
      bins, bins, s.p99_step_s);
}

/// Why the segments are too short and what to do, one line each: the
/// remedy for irregular timestamps when the time steps split the series,
/// else "record for longer".
std::string short_data_help(const SamplingStats& s) {
  if (s.outside_window > 0) {
    return fmt::format("gyro-report allan: reason: {}\ngyro-report allan: remedy: {}\n", split_reason(s),
                       irregular_remedy(s));
  }
  return fmt::format(
      "gyro-report allan: reason: the longest segment is {:.6g} s ({} samples); the longest tau is a quarter "
      "of it\n"
      "gyro-report allan: remedy: record for longer (an hour reaches tau = 15 min)\n",
      s.longest_segment_s, s.longest_segment_samples);
}

/// The bins --resample made, one line (no newline).
std::string resample_line(const ResampleStats& r) {
  return fmt::format(
      "resampled to bins of {:.6g} s (tau0): {} bins, {} empty ({} gap(s), never filled), mean {:.4g} "
      "samples per bin{}, {} NaN sample(s) not counted",
      r.bin_s, r.bins, r.empty_bins, r.gaps, r.mean_samples_per_bin,
      std::isfinite(r.white_noise_factor) ? fmt::format(" (white-noise factor {:.3g})", r.white_noise_factor)
                                          : std::string(),
      r.dropped);
}

/// Why resampled data is still too short and what to do, one line each.
std::string short_resampled_help(const ResampleStats& r, const SamplingStats& s) {
  std::string o = fmt::format("gyro-report allan: reason: {}\n", resample_line(r));
  if (r.gaps > 0) {
    return o +
           fmt::format(
               "gyro-report allan: remedy: longer bins (a pause longer than S can leave a bin empty, which "
               "splits the series; the 99th percentile step is {:.6g} s), or record for longer\n",
               s.p99_step_s);
  }
  return o +
         "gyro-report allan: remedy: shorter bins (the curve needs a few dozen bins at least), or record for "
         "longer\n";
}

nlohmann::ordered_json resample_json(const ResampleStats& r) {
  return {{"bin_s", r.bin_s},
          {"bins", r.bins},
          {"empty_bins", r.empty_bins},
          {"gaps", r.gaps},
          {"grids", r.grids},
          {"samples", r.binned},
          {"dropped", r.dropped},
          {"mean_samples_per_bin", r.mean_samples_per_bin},
          {"white_noise_factor", r.white_noise_factor}};
}

nlohmann::ordered_json sampling_json(const SamplingStats& s) {
  return {{"timestamps", s.timestamps},
          {"non_finite_times", s.non_finite},
          {"steps", s.steps},
          {"non_increasing", s.non_increasing},
          {"median_step_s", s.median_step_s},
          {"p01_step_s", s.p01_step_s},
          {"p99_step_s", s.p99_step_s},
          {"gap_factor", s.gap_factor},
          {"window_low_s", s.window_low_s},
          {"window_high_s", s.window_high_s},
          {"outside_window", s.outside_window},
          {"outside_share", s.outside_share},
          {"segments", s.segments},
          {"longest_segment_s", s.longest_segment_s},
          {"longest_segment_samples", s.longest_segment_samples},
          {"accepted_p01_step_s", s.accepted_p01_step_s},
          {"accepted_p99_step_s", s.accepted_p99_step_s}};
}

}  // namespace gyro::report
