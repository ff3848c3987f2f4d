// gyro/warm_up.h: how long to wait after power-on before calibrating, from
// the warm-up curve of the die temperature in a record started at power-on.
//
// The MPU6050's bias follows its die temperature, which moves most in the
// first minutes after power-on (the die warms, or cools towards the air).
// A calibration taken while it still moves is stale a minute later. The
// rule: the record's temperature is cut into bins of time (gyro/
// temperature_fit.h, bin_by_time, the temperature alone), a warm-up curve
//
//   T(t) = T_final + A * exp(-t / tau)        (t from the record's first row)
//
// is fitted to the bins' means by least squares (T_final and A linear for a
// given tau; tau by a log-spaced scan from a quarter bin to 1000 records
// long, refined by golden-section search), and the wait is the time after
// which the curve stays within `tolerance_c` of T_final:
//
//   wait = tau * ln(|A| / tolerance_c)        (0 when |A| <= tolerance_c)
//
// Fitting the curve, not reading the last bin, lets a record that ends
// before the die has quite settled still say where it settles; a wait past
// the record's end is marked as extrapolated. A curve that is a straight line
// within the record (tau at the top of the scan) shows no settling at all:
// `settling_seen` is false and the wait is NaN (unknown: record longer).
// First of all, though: a record whose every bin is within `tolerance_c` of
// its last bin has settled from its start (`settled_from_start`) and the
// wait is 0, whatever the curve (a flat record's fit is noise).
//
// With a tolerance on the bias instead (fit_warm_up_for_bias), the
// temperature tolerance is that over the largest fitted |k| of the axes.
//
//   auto w = gyro::fit_warm_up(rec.t_s, rec.temp_c, gyro::WarmUpOptions{});
//   if (w) fmt::print("wait {:.0f} s after power-on\n", w->wait_s);
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "gyro/result.h"
#include "gyro/temperature_fit.h"
#include "gyro/temperature_record.h"

namespace gyro {

/// How the warm-up is fitted.
struct WarmUpOptions {
  double bin_s = 1.0;        ///< bin length, s (> 0)
  double tolerance_c = 0.5;  ///< how close to T_final counts as settled, deg C (> 0)
};

/// The fitted warm-up curve and the wait.
struct WarmUp {
  double final_c = 0;         ///< T_final, deg C
  double amplitude_c = 0;     ///< A = T(0) - T_final, deg C (> 0: the die cools; < 0: it warms)
  double tau_s = 0;           ///< time constant, s
  double residual_rms_c = 0;  ///< rms of the bins' means about the curve, deg C
  /// tau * ln(|A| / tolerance), 0 when |A| <= tolerance or settled_from_start,
  /// NaN when !settling_seen (and not settled from the start).
  double wait_s = 0;
  double record_s = 0;              ///< the last fitted bin's mean time, s
  bool within_record = true;        ///< wait_s <= record_s (else extrapolated past the record's end)
  bool settling_seen = true;        ///< tau below the top of its scan (the record shows the curve bend)
  bool settled_from_start = false;  ///< every bin within tolerance_c of the last bin
  std::size_t bins = 0;             ///< bins fitted
};

/// Fits the warm-up of the record `t_s`, `temp_c` (same length; NaN rows
/// skipped). too_few_points with fewer than 4 bins (the message gives the
/// bins and bin length: record longer, or give shorter bins);
/// invalid_argument for a bad bin length or tolerance, or lengths that differ.
Result<WarmUp> fit_warm_up(std::span<const double> t_s, std::span<const double> temp_c,
                           const WarmUpOptions& options);

/// The wait with a tolerance on the bias instead of the temperature: each
/// gyro axis's coefficient k is fitted on the same record
/// (fit_temperature_coefficient with `fit`), and the temperature tolerance
/// is bias_tolerance_dps / |k| of the axis with the largest resolved |k|
/// (the bias of every axis then stays within bias_tolerance_dps).
struct BiasWarmUp {
  WarmUp warm_up;              ///< fit_warm_up at that temperature tolerance
  std::string axis;            ///< the axis with the largest |k| ("gx_dps", ...)
  double coeff_dps_per_c = 0;  ///< its k
  double tolerance_c = 0;      ///< bias_tolerance_dps / |k| (+inf when k = 0)
};

/// fit_warm_up of `record` at the temperature tolerance its fitted
/// coefficients give for `bias_tolerance_dps` (> 0); `options.tolerance_c`
/// is ignored. Errors: invalid_argument (a bias tolerance not > 0, no gyro
/// column), the fits' errors (too few bins), not_found when no axis's
/// coefficient is resolved (the message gives the range and says to give a
/// temperature tolerance instead). A largest k of exactly 0 makes the
/// tolerance infinite and the wait 0.
Result<BiasWarmUp> fit_warm_up_for_bias(const TemperatureRecord& record, double bias_tolerance_dps,
                                        const WarmUpOptions& options, const TemperatureFitOptions& fit);

}  // namespace gyro
