// gyro/aggregate.h: statistics over runs (the paper's Average and Standard
// error rows) and the reduction in percent between two conditions.
//
// For values x_1..x_n (e.g. the slopes of the 5 runs at one N):
//   mean               = sum x / n
//   sample_sd          = sqrt(sum (x - mean)^2 / (n - 1))       (needs n >= 2)
//   standard_error     = sample_sd / sqrt(n)                      (needs n >= 2)
//   min, max
// and between two values (e.g. the average slope at N=10 and at N=1000):
//   reduction_percent(from, to) = (from - to) / from * 100
//
// All functions check their input: empty input or n < 2 where the formula
// needs it is Errc::too_few_points; a NaN or infinite value, or a reduction
// from 0, is Errc::invalid_argument. Means use two passes so that values
// with a large common offset keep their spread.
//
//   std::vector<double> slopes{0.0048, 0.0074, 0.0092, 0.0755, 0.0020};
//   auto s = gyro::summarize(slopes);            // s->mean = 0.01978
//   auto se = s->standard_error;                 // 0.01396 (optional: absent with n = 1)
//   auto red = gyro::reduction_percent(0.01978, 0.00332);  // 83.2 %
#pragma once

#include <cstddef>
#include <optional>
#include <span>

#include "gyro/result.h"

namespace gyro {

/// Everything aggregate computes over one set of values.
struct Summary {
  std::size_t count = 0;                  ///< n
  double mean = 0.0;                      ///< arithmetic mean
  std::optional<double> sample_sd;        ///< sample standard deviation (n - 1); absent when n = 1
  std::optional<double> standard_error;   ///< sample_sd / sqrt(n); absent when n = 1
  double min = 0.0;                       ///< smallest value
  double max = 0.0;                       ///< largest value
};

/// The mean. too_few_points when empty, invalid_argument on a NaN/infinite value.
[[nodiscard]] Result<double> mean(std::span<const double> values);

/// The sample standard deviation (divisor n - 1). too_few_points when n < 2,
/// invalid_argument on a NaN/infinite value.
[[nodiscard]] Result<double> sample_sd(std::span<const double> values);

/// The standard error of the mean, sample_sd / sqrt(n). too_few_points when
/// n < 2, invalid_argument on a NaN/infinite value.
[[nodiscard]] Result<double> standard_error(std::span<const double> values);

/// The smallest value. too_few_points when empty, invalid_argument on NaN/inf.
[[nodiscard]] Result<double> min_value(std::span<const double> values);

/// The largest value. too_few_points when empty, invalid_argument on NaN/inf.
[[nodiscard]] Result<double> max_value(std::span<const double> values);

/// All of the above at once; sample_sd and standard_error are absent when
/// n = 1. too_few_points when empty, invalid_argument on a NaN/infinite value.
[[nodiscard]] Result<Summary> summarize(std::span<const double> values);

/// The reduction from `from` to `to` in percent, (from - to) / from * 100
/// (positive when `to` is smaller; 100 when `to` is 0). invalid_argument when
/// `from` is 0 or either value is NaN/infinite.
[[nodiscard]] Result<double> reduction_percent(double from, double to);

}  // namespace gyro
