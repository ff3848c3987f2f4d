// Statistics over runs and the reduction between conditions. See gyro/aggregate.h.
#include "gyro/aggregate.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace gyro {
namespace {

Result<void> check(std::span<const double> values, std::size_t min_count, const char* what) {
  if (values.size() < min_count) {
    return make_error(Errc::too_few_points,
                      fmt::format("{} needs at least {} value{}, got {}", what, min_count, min_count == 1 ? "" : "s",
                                  values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return make_error(Errc::invalid_argument,
                        fmt::format("{}: value {} of {} is not finite ({})", what, i + 1, values.size(), values[i]));
    }
  }
  return {};
}

// Two passes: the mean of the deviations from a first mean corrects it, so
// values with a large common offset keep their spread.
double mean_unchecked(std::span<const double> values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  const double m0 = sum / static_cast<double>(values.size());
  double corr = 0.0;  // second pass: the mean of the deviations
  for (double v : values) corr += v - m0;
  return m0 + corr / static_cast<double>(values.size());
}

double sample_sd_unchecked(std::span<const double> values) {
  const double m = mean_unchecked(values);
  double ss = 0.0;
  for (double v : values) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(values.size() - 1));
}

}  // namespace

Result<double> mean(std::span<const double> values) {
  if (auto ok = check(values, 1, "a mean"); !ok) return ok.error();
  return mean_unchecked(values);
}

Result<double> sample_sd(std::span<const double> values) {
  if (auto ok = check(values, 2, "a sample standard deviation"); !ok) return ok.error();
  return sample_sd_unchecked(values);
}

Result<double> standard_error(std::span<const double> values) {
  if (auto ok = check(values, 2, "a standard error"); !ok) return ok.error();
  return sample_sd_unchecked(values) / std::sqrt(static_cast<double>(values.size()));
}

Result<double> min_value(std::span<const double> values) {
  if (auto ok = check(values, 1, "a minimum"); !ok) return ok.error();
  return *std::min_element(values.begin(), values.end());
}

Result<double> max_value(std::span<const double> values) {
  if (auto ok = check(values, 1, "a maximum"); !ok) return ok.error();
  return *std::max_element(values.begin(), values.end());
}

Result<Summary> summarize(std::span<const double> values) {
  if (auto ok = check(values, 1, "a summary"); !ok) return ok.error();
  Summary s;
  s.count = values.size();
  s.mean = mean_unchecked(values);
  if (values.size() >= 2) {
    s.sample_sd = sample_sd_unchecked(values);
    s.standard_error = *s.sample_sd / std::sqrt(static_cast<double>(values.size()));
  }
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

Result<double> reduction_percent(double from, double to) {
  if (!std::isfinite(from) || !std::isfinite(to)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("a reduction needs finite values, got from {} to {}", from, to));
  }
  if (from == 0.0) {
    return make_error(Errc::invalid_argument,
                      fmt::format("a reduction from 0 is undefined (to {})", to));
  }
  return (from - to) / from * 100.0;
}

}  // namespace gyro
