// gyro/rate_series.h: timed rate samples (a rate stream, another logger's
// rate column) made into the series the Allan deviation takes: its tau0,
// and a NaN wherever a time step leaves the gap window, so that the curve
// splits there instead of bridging a gap as if it were one step.
//
//   const double tau0 = gyro::rate_tau0_s(sampling.median_step_s, intervals_us);
//   std::vector<double> series;
//   const std::size_t gaps = gyro::append_split_at_gaps(t_s, rate_dps, tau0, 1.5, series);
//   auto curve = gyro::allan_from_rate_in_place(series, tau0, opt);
//
// Files pooled while they are read (t_s and rate of every file one after the
// other, a NaN in both between files) are split in place, without a copy:
//
//   const std::size_t gaps = gyro::split_pooled_at_gaps(pooled_t_s, pooled_rate, tau0, 1.5);
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace gyro {

/// The sample step of rate recordings: `median_step_s` (the median step of
/// their timestamps, gyro/sampling.h), or the `# interval_us` every file
/// states when they all state the same one and it agrees with the median
/// within 0.1 % (timestamps written with 6 decimals give a median of
/// 0.004999999999999 s for 5 ms; the device's interval is exact). Returns
/// the median as given (NaN or <= 0 when there is no step) otherwise.
double rate_tau0_s(double median_step_s, std::span<const std::optional<double>> intervals_us) noexcept;

/// Appends one file's `rate` (aligned with `t_s`, same length) to `out`,
/// with a NaN before every sample whose step from the one before lies
/// outside [tau0/G, tau0*G] (a NaN step too): the gap ends the segment.
/// Returns how many gaps it marked. `tau0_s` > 0, `gap_factor` > 1.
std::size_t append_split_at_gaps(std::span<const double> t_s, std::span<const double> rate, double tau0_s,
                                 double gap_factor, std::vector<double>& out);

/// append_split_at_gaps over files pooled in place: `rate` (aligned with
/// `t_s`, same length) gets a NaN inserted before every sample whose step
/// from the one before lies outside [tau0/G, tau0*G]. A NaN in `t_s` is the
/// separator between two files (its rate is the separator's NaN): the steps
/// on either side of it are no gap, as two append_split_at_gaps calls with
/// a NaN pushed between give. The files' own timestamps must be finite.
/// Grows `rate` by the gaps, within its capacity when that suffices. Returns
/// how many gaps it marked. `tau0_s` > 0, `gap_factor` > 1.
std::size_t split_pooled_at_gaps(std::span<const double> t_s, std::vector<double>& rate, double tau0_s,
                                 double gap_factor);

}  // namespace gyro
