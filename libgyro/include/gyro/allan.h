// gyro/allan.h: overlapping Allan deviation of a still gyro recording (a
// rate, an angle or a timestamped angle series), with confidence intervals,
// that gaps and NaN never poison: they split the series into segments, which
// are pooled. The estimator (NIST SP 1065 eq. (11), allantools' oadev), the
// segments and the intervals: docs/allan.md, "How the curve is computed".
//
//   gyro::AllanOptions opt;              // 20 taus per decade
//   auto curve = gyro::allan_from_rate(rate_dps, 0.005, opt);
//   if (!curve) return fail(curve.error());
//   for (const gyro::AllanPoint& p : curve->points) print(p.tau_s, p.adev_dps);
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gyro/chi_square.h"  // chi2_quantile(), which the intervals use
#include "gyro/result.h"

namespace gyro {

/// Power-law noise types by the exponent alpha of the rate (frequency) PSD,
/// S_y(f) ~ f^alpha, as NIST SP 1065 and allantools number them. In gyro
/// words: white_phase = angle quantisation/white angle noise, white_rate =
/// angle random walk, flicker_rate = bias instability, random_walk_rate =
/// rate random walk.
enum class PowerLawNoise : int {
  white_phase = 2,
  flicker_phase = 1,
  white_rate = 0,
  flicker_rate = -1,
  random_walk_rate = -2,
};

/// How the tau values are chosen (tau = m * tau0, integer m >= 1).
enum class TauSpacing {
  per_decade,  ///< `per_decade` log-spaced m per decade (duplicates removed)
  octave,      ///< m = 1, 2, 4, 8, ...
  all,         ///< every m (slow on long series: O(n^2))
};

/// Options of the Allan deviation.
struct AllanOptions {
  TauSpacing spacing = TauSpacing::per_decade;  ///< how the taus are chosen
  int per_decade = 20;                          ///< taus per decade for TauSpacing::per_decade (1..1000)
  /// Largest m as a fraction of the longest segment's points: m <= (n-1)/2 is
  /// the estimator's limit; the default keeps at least ~4 independent
  /// windows (allantools' "stop ratio" for oadev is 4). In (0, 0.5].
  double max_m_fraction = 0.25;
  /// Confidence level of the intervals, in (0, 1); default one sigma (erf(1/sqrt 2)).
  double confidence = 0.6826894921370859;
  /// When true, each tau's EDF noise type is identified from the curve (its
  /// smoothed local log-log slope, no lone jumps, white phase only at the
  /// short end; docs/allan.md, "How the curve is computed"); when false,
  /// `noise` is used for every tau.
  bool auto_noise = true;
  PowerLawNoise noise = PowerLawNoise::white_rate;  ///< used when !auto_noise
  /// Timestamped input only: a step dt outside [tau0/gap_factor, tau0*gap_factor]
  /// ends a segment (tau0 = the median step). > 1.
  double gap_factor = 1.5;
  /// Threads to compute with: 0 = one per hardware thread. The series is cut
  /// into fixed chunks whose sums are added in order, so the curve is the
  /// same, bit for bit, for every thread count on one machine (across CPUs
  /// the AVX2 and AVX-512 kernels round differently in the last bits).
  unsigned threads = 0;
};

/// One tau of the curve.
struct AllanPoint {
  double tau_s = 0;                                 ///< averaging time m * tau0, seconds
  std::uint64_t m = 0;                              ///< averaging factor (tau / tau0)
  double adev_dps = 0;                              ///< overlapping Allan deviation, deg/s
  double ci_low_dps = 0;                            ///< lower end of the confidence interval, deg/s
  double ci_high_dps = 0;                           ///< upper end of the confidence interval, deg/s
  double edf = 0;                                   ///< equivalent degrees of freedom (summed over segments)
  std::uint64_t terms = 0;                          ///< second differences pooled (summed over segments)
  PowerLawNoise noise = PowerLawNoise::white_rate;  ///< noise type the EDF assumed
};

/// A whole curve and how the input was cut.
struct AllanCurve {
  double tau0_s = 0;               ///< sample period used, seconds
  std::vector<AllanPoint> points;  ///< increasing tau
  std::size_t segments = 0;        ///< segments the input was split into (>= 1)
  std::size_t samples_used = 0;    ///< input values inside the segments used
  std::size_t non_finite = 0;      ///< NaN/inf values dropped (each ends a segment)
  std::size_t time_gaps = 0;       ///< timestamp steps that ended a segment
  std::size_t short_segments = 0;  ///< segments too short for even m = 1 (ignored)
  /// True when the input was split (segments > 1, or values were dropped).
  [[nodiscard]] bool split() const noexcept { return segments > 1 || non_finite > 0 || time_gaps > 0; }
  /// Human-readable notes on the splitting ("split into 3 segments at 2 NaN and 1 time gap").
  std::vector<std::string> notes;
  /// Angle points of each segment used, in input order: a point's EDF is
  /// allan_edf summed over them, which is what a later change of its noise
  /// type recomputes it from (gyro/allan_noise_from_fit.h).
  std::vector<std::size_t> segment_points;
  double confidence = 0;  ///< confidence level of the intervals (AllanOptions::confidence)
};

/// Allan deviation of a rate series (deg/s) sampled every `tau0_s` seconds,
/// integrated to an angle first (mean removed, as allantools'
/// frequency2phase). NaN/inf values are dropped and split the series. The input is only read:
/// besides the curve, the memory used is under 1 % of the input's size (the
/// checkpoints). Fails with
/// invalid_argument (tau0_s not finite and > 0, bad options) or
/// too_few_points (no segment with at least 2 finite samples).
Result<AllanCurve> allan_from_rate(std::span<const double> rate_dps, double tau0_s,
                                   const AllanOptions& options = {});

/// The same through the phase: `rate_dps` is overwritten with its integral
/// (the angle, deg, less x_0 = 0) and the phase kernel is applied, which is
/// faster than allan_from_rate (bench/allan.md); the curves agree to rounding
/// (about 1e-12 relative), not bit for bit. After the call the buffer's
/// content is unspecified. Same failures as allan_from_rate.
Result<AllanCurve> allan_from_rate_in_place(std::span<double> rate_dps, double tau0_s,
                                            const AllanOptions& options = {});

/// Allan deviation of an angle series (deg) sampled every `tau0_s` seconds
/// (e.g. a still yaw log); the result is in deg/s. NaN/inf split the series.
/// Fails with invalid_argument or too_few_points (no segment with 3 points).
Result<AllanCurve> allan_from_angle(std::span<const double> angle_deg, double tau0_s,
                                    const AllanOptions& options = {});

/// Allan deviation of a timestamped angle series (t_s increasing, seconds;
/// yaw_deg, deg), e.g. the rows of a run log. tau0 is the median step; a step
/// outside the gap_factor band, a non-increasing or non-finite time, or a
/// non-finite angle split the series. Steps inside the band are treated as
/// exactly tau0 (jitter is ignored). Fails with invalid_argument (sizes
/// differ, bad options), too_few_points (fewer than 3 usable points).
Result<AllanCurve> allan_from_timed_angle(std::span<const double> t_s, std::span<const double> yaw_deg,
                                          const AllanOptions& options = {});

/// The averaging factors m for a series of `points` angle points (the
/// longest segment), following `options` (spacing, per_decade,
/// max_m_fraction); increasing and unique, possibly empty.
std::vector<std::uint64_t> allan_factors(std::size_t points, const AllanOptions& options);

/// Equivalent degrees of freedom of one overlapping-ADEV estimate from
/// `points` angle points at averaging factor m, noise type `noise` (NIST SP
/// 1065 Table 5; allantools ci.edf_simple), except at m = 1 for flicker and
/// random-walk rate noise: Greenhall's exact BasicSum for sampled data
/// (Table 5's flicker entry there, 2(N-2)/(2.3N-4.9), is below 1 for any N).
/// Returns 0 when n < 2m + 1.
double allan_edf(std::size_t points, std::uint64_t m, PowerLawNoise noise) noexcept;

/// The noise type a local log-log slope of sigma (d ln sigma / d ln tau)
/// points to: <= -0.75 white_phase, < -0.25 white_rate, < 0.25 flicker_rate,
/// else random_walk_rate (rate ramp, slope +1, also maps there).
PowerLawNoise noise_from_adev_slope(double slope) noexcept;

}  // namespace gyro
