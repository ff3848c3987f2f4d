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

std::size_t split_pooled_at_gaps(std::span<const double> t_s, std::vector<double>& rate, double tau0_s,
                                 double gap_factor) {
  const double low = tau0_s / gap_factor;
  const double high = tau0_s * gap_factor;
  // A step between two finite timestamps outside the window: a NaN step is
  // a separator's, never a gap (the comparisons are false for NaN, so test
  // the window and the finiteness apart).
  auto gap_before = [&](std::size_t j) {
    const double dt = t_s[j] - t_s[j - 1];
    return !(dt >= low && dt <= high) && std::isfinite(dt);
  };
  const std::size_t n = rate.size();
  std::size_t gaps = 0;
  for (std::size_t j = 1; j < n; ++j) gaps += gap_before(j) ? 1u : 0u;
  if (gaps == 0) return 0;
  // From the back, every sample moves up by the gaps before it.
  rate.resize(n + gaps);
  std::size_t shift = gaps;
  for (std::size_t j = n; j-- > 1 && shift > 0;) {
    rate[j + shift] = rate[j];
    if (gap_before(j)) rate[j + --shift] = std::numeric_limits<double>::quiet_NaN();
  }
  return gaps;
}

}  // namespace gyro
