// gyro/sampling.h: how regular a recording's timestamps are, measured before
// any Allan deviation is computed from them.
//
// The Allan deviation assumes samples tau0 apart. A recording split at every
// step outside the gap window [median/G, median*G] (G = the gap factor, as
// gyro/allan.h splits) can fall into many short segments (a PC logger
// reading in bursts), and a wide window that keeps it whole puts samples at
// the wrong times on the tau axis. SamplingStats says which case a
// recording is in: the step distribution, the share outside the window, the
// segments the window leaves, and whether the steps it accepts are close
// enough to tau0 for tau = m * tau0 to hold (steps_keep_tau()).
//
//   const gyro::SamplingStats s = gyro::measure_sampling(t_s, 1.5);
//   if (!gyro::steps_keep_tau(s)) return refuse(s);   // tau axis would be wrong
//   print(s.median_step_s, s.outside_share, s.segments, s.longest_segment_s);
#pragma once

#include <cstddef>
#include <limits>
#include <span>

namespace gyro {

/// The value of a statistic with no step to take it from.
inline constexpr double kNoStep = std::numeric_limits<double>::quiet_NaN();

/// The accepted steps' 1st and 99th percentile must lie inside
/// [tau0 / kTauStepBound, tau0 * kTauStepBound] for the tau axis to be
/// trusted: the default gap window, so a default split never trips it.
inline constexpr double kTauStepBound = 1.5;

/// Time-step statistics of one series of timestamps (see measure_sampling).
/// A "step" is t[i] - t[i-1] between two adjacent finite timestamps; a NaN or
/// infinite timestamp is dropped and ends a segment (no step spans it).
struct SamplingStats {
  double gap_factor = 0;           ///< G the window was built with
  std::size_t timestamps = 0;      ///< finite timestamps
  std::size_t non_finite = 0;      ///< NaN/inf timestamps dropped
  std::size_t steps = 0;           ///< steps (increasing or not)
  std::size_t non_increasing = 0;  ///< steps <= 0 (the clock stood still or went back)
  /// Of the increasing steps: the median (the upper one for an even count,
  /// the tau0 gyro/allan.h uses), and the 1st and 99th percentile (the
  /// nearest rank, index floor(q * (count - 1)) of the sorted steps). NaN
  /// when there is no increasing step.
  double median_step_s = kNoStep, p01_step_s = kNoStep, p99_step_s = kNoStep;
  /// The smallest and the largest increasing step; NaN when there is none.
  double min_step_s = kNoStep, max_step_s = kNoStep;
  double window_low_s = kNoStep, window_high_s = kNoStep;  ///< [median/G, median*G]; NaN without a median
  std::size_t outside_window = 0;  ///< steps outside the window (non-increasing ones included)
  double outside_share = 0;        ///< outside_window / steps; 0 without steps
  /// The steps inside the window: their 1st and 99th percentile (as above);
  /// NaN when none is.
  double accepted_p01_step_s = kNoStep, accepted_p99_step_s = kNoStep;
  std::size_t segments = 0;                 ///< runs of finite timestamps joined by in-window steps
  std::size_t longest_segment_samples = 0;  ///< timestamps in the longest segment (the first of equals)
  double longest_segment_s = 0;             ///< its last minus its first timestamp
};

/// Measures `t_s` (seconds, in recording order; NaN allowed) against the gap
/// window of `gap_factor` (> 1; a value <= 1 or NaN leaves every step outside).
/// Never fails: fewer than 2 finite timestamps give steps = 0, NaN median and
/// percentiles, outside_share 0, and segments = the finite timestamps (0 or
/// 1 each between NaN), each 1 sample and 0 s long. Keeps no copy of the
/// steps while they take at most 4096 distinct values (a regular clock);
/// beyond that, a copy of the increasing and of the accepted steps.
SamplingStats measure_sampling(std::span<const double> t_s, double gap_factor);

/// True when the steps the window accepts keep tau = m * tau0 right: their
/// 1st and 99th percentile lie in [median / kTauStepBound, median *
/// kTauStepBound]. False when no step is accepted (nothing to compute on).
[[nodiscard]] bool steps_keep_tau(const SamplingStats& s) noexcept;

}  // namespace gyro
