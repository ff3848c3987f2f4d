// gyro/temperature_fit.h: a gyro axis's rate against the die temperature,
// the coefficient k in deg/s per deg C of rate = a + k * T, fitted by least
// squares over bins of time (single samples are far too noisy), with a
// standard error that allows for correlated bins. The binning, the line and
// its standard error: docs/temperature.md, "`gyro-report temp`: the
// coefficient".
//
//   gyro::TemperatureFitOptions opt;  // 10 s bins, at least 1 deg C covered
//   auto f = gyro::fit_temperature_coefficient(rec.t_s, rec.temp_c, rec.rate_dps[0], opt);
//   if (f && f->resolved) use(f->coeff_dps_per_c, f->coeff_se_dps_per_c);
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "gyro/result.h"

namespace gyro {

/// One bin of time: the means of its usable rows.
struct TimeBin {
  double t_start_s = 0;  ///< the bin's start, s (t0 + i * bin_s)
  double t_mean_s = 0;   ///< mean time of its usable rows, s
  double temp_c = 0;     ///< mean temperature, deg C
  double rate_dps = 0;   ///< mean rate, deg/s (0 when binned without a rate)
  std::size_t rows = 0;  ///< usable rows (temperature, and rate if given, finite)
};

/// The bins of time of a record: bin i holds the rows with
/// t0 + i * bin_s <= t_s < t0 + (i + 1) * bin_s (t0 the first row's time),
/// and gives the means of its usable rows. `t_s` and `temp_c`
/// have the same length and `rate_dps` that length too, or is empty (the
/// temperature alone: a row is usable when its temperature is finite).
/// `bin_s` > 0 and finite; t_s never decreasing (NaN times are skipped).
/// Bins with no usable row or fewer than half the fullest bin's are left
/// out (the record's cut last bin, a stretch of lost slots), so that every
/// bin weighs about the same; `dropped`, when not null, receives how many
/// non-empty ones were.
/// invalid_argument on lengths that differ or a bad bin_s.
Result<std::vector<TimeBin>> bin_by_time(std::span<const double> t_s, std::span<const double> temp_c,
                                         std::span<const double> rate_dps, double bin_s,
                                         std::size_t* dropped = nullptr);

/// How the coefficient is fitted.
struct TemperatureFitOptions {
  double bin_s = 10.0;       ///< bin length, s (> 0)
  double min_range_c = 1.0;  ///< the bins' temperatures must span at least this, deg C (>= 0)
};

/// The fitted line rate = intercept + k * T over the bins.
struct TemperatureFit {
  bool resolved = false;          ///< the range covered is >= min_range_c (and > 0)
  double coeff_dps_per_c = 0;     ///< k, deg/s per deg C (NaN when not resolved)
  double coeff_se_dps_per_c = 0;  ///< its standard error (NaN when not resolved)
  double intercept_dps = 0;       ///< a, the rate at 0 deg C (NaN when not resolved)
  double r2 = 0;                  ///< R^2 of the line over the bins (NaN when not resolved; 1 if SS_tot = 0)
  /// F, the factor correlated bins put on the slope's variance (>= 1; NaN
  /// when not resolved): coeff_se is sqrt(F) times the independent bins'.
  double se_inflation = 1;
  double temp_min_c = 0;          ///< the coolest bin's mean temperature
  double temp_max_c = 0;          ///< the warmest bin's
  std::size_t bins = 0;           ///< bins fitted
  std::size_t bins_dropped = 0;   ///< non-empty bins left out (too few rows)
  std::size_t rows = 0;           ///< rows in the fitted bins

  [[nodiscard]] double range_c() const noexcept { return temp_max_c - temp_min_c; }
};

/// Fits one axis: k = S_Tr / S_TT over the bins, its standard error widened
/// by F for correlated bins (docs/temperature.md, "The line"). A range
/// below min_range_c says nothing about k: the fit is then not resolved,
/// with NaN rather than a plausible wrong number. The spans as
/// bin_by_time's, rate not empty. too_few_points when fewer than 3 bins remain (the message
/// gives the bins and the bin length: record longer or bin shorter);
/// invalid_argument as bin_by_time, or min_range_c negative or NaN.
Result<TemperatureFit> fit_temperature_coefficient(std::span<const double> t_s,
                                                   std::span<const double> temp_c,
                                                   std::span<const double> rate_dps,
                                                   const TemperatureFitOptions& options);

}  // namespace gyro
