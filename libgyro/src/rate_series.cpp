// Timed rate samples into the Allan deviation's series (gyro/rate_series.h).
#include "gyro/rate_series.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyro {

double rate_tau0_s(double median_step_s, std::span<const std::optional<double>> intervals_us) noexcept {
  if (intervals_us.empty() || !intervals_us.front()) return median_step_s;
  const double first = *intervals_us.front();
  const bool same = std::all_of(intervals_us.begin(), intervals_us.end(),
                                [&](const std::optional<double>& v) { return v && *v == first; });
  if (same && std::fabs(first * 1e-6 - median_step_s) <= 1e-3 * median_step_s) return first * 1e-6;
  return median_step_s;
}

std::size_t append_split_at_gaps(std::span<const double> t_s, std::span<const double> rate, double tau0_s,
                                 double gap_factor, std::vector<double>& out) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double low = tau0_s / gap_factor;
  const double high = tau0_s * gap_factor;
  std::size_t gaps = 0;
  out.reserve(out.size() + rate.size());
  for (std::size_t j = 0; j < rate.size(); ++j) {
    if (j > 0) {
      const double dt = t_s[j] - t_s[j - 1];
      if (!(dt >= low && dt <= high)) {
        out.push_back(kNaN);
        ++gaps;
      }
    }
    out.push_back(rate[j]);
  }
  return gaps;
}

}  // namespace gyro
