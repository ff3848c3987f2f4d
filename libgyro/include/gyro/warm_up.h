// gyro/warm_up.h: how long to wait after power-on before calibrating, from
// the warm-up curve of the die temperature in a record started at power-on:
// T(t) = T_final + A * exp(-t / tau) fitted to bins of the temperature, and
// the time after which it stays within a tolerance of T_final. The rule:
// docs/temperature.md, "`gyro-report recommend --warmup`: the wait after
// power-on".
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
/// skipped): T(t) = T_final + A * exp(-t / tau), t from the record's first
/// row, by least squares over bin_by_time's bins of the temperature alone.
/// The wait is tau * ln(|A| / tolerance_c), read off the curve rather than
/// the last bin, so that a record that ends before the die has quite settled
/// still says where it settles (within_record false past its end); 0 when
/// every bin is within tolerance_c of the last one (a flat record's fit is
/// noise); NaN when the record shows no bend (settling_seen false).
/// too_few_points with fewer than 4 bins (the message gives the bins and bin
/// length: record longer, or give shorter bins);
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
