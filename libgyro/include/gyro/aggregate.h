// gyro/aggregate.h: statistics over runs (the paper's Average and Standard
// error rows) and the reduction in percent between two conditions. Every
// function checks its input: empty or too few values, a NaN or infinite
// value, a reduction from 0 fail (each declaration says how).
//
//   std::vector<double> slopes{0.0048, 0.0074, 0.0092, 0.0755, 0.0020};
//   auto s = gyro::summarize(slopes);            // s->mean = 0.01978
//   auto se = s->standard_error;                 // 0.01398 (optional: absent with n = 1)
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

/// The mean, sum x / n. too_few_points when empty, invalid_argument on a
/// NaN/infinite value.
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
