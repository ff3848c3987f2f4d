// temperature_fit: rate against die temperature over bins of time (see
// gyro/temperature_fit.h).
#include "gyro/temperature_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gyro {

Result<std::vector<TimeBin>> bin_by_time(std::span<const double> t_s, std::span<const double> temp_c,
                                         std::span<const double> rate_dps, double bin_s,
                                         std::size_t* dropped) {
  if (t_s.size() != temp_c.size() || (!rate_dps.empty() && rate_dps.size() != t_s.size())) {
    return make_error(Errc::invalid_argument, "bin_by_time: t_s, temp_c and rate_dps differ in length");
  }
  if (!(bin_s > 0.0) || !std::isfinite(bin_s)) {
    return make_error(Errc::invalid_argument, fmt::format("bin length {} s is not a positive number", bin_s));
  }
  const bool with_rate = !rate_dps.empty();
  std::vector<TimeBin> all;
  double t0 = std::numeric_limits<double>::quiet_NaN();
  // Sums per bin, kept relative to the bin's first usable values so that a
  // large offset (a rate of 4.5 deg/s, 30 deg C) costs no digits.
  struct Sums {
    double t_ref = 0, temp_ref = 0, rate_ref = 0, st = 0, stemp = 0, srate = 0;
  } s;
  std::size_t current = std::numeric_limits<std::size_t>::max();
  auto close = [&] {
    if (all.empty() || all.back().rows == 0) return;
    TimeBin& b = all.back();
    const double n = static_cast<double>(b.rows);
    b.t_mean_s = s.t_ref + s.st / n;
    b.temp_c = s.temp_ref + s.stemp / n;
    b.rate_dps = with_rate ? s.rate_ref + s.srate / n : 0.0;
  };
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const double t = t_s[i];
    if (!std::isfinite(t)) continue;
    if (std::isnan(t0)) t0 = t;
    const double temp = temp_c[i];
    const double rate = with_rate ? rate_dps[i] : 0.0;
    if (!std::isfinite(temp) || !std::isfinite(rate)) continue;
    const double at = std::floor((t - t0) / bin_s);
    // 2^53: beyond it bins are not told apart (and a size_t may not hold it).
    if (!(at >= 0.0) || at >= 9007199254740992.0 ||
        (current != std::numeric_limits<std::size_t>::max() && static_cast<std::size_t>(at) < current)) {
      return make_error(Errc::invalid_argument,
                        fmt::format("row {}: t_s {} goes backwards or is too far from the first row's {} for "
                                    "bins of {:g} s",
                                    i, t, t0, bin_s));
    }
    const auto index = static_cast<std::size_t>(at);
    if (index != current) {
      close();
      current = index;
      all.push_back(TimeBin{t0 + static_cast<double>(index) * bin_s, 0, 0, 0, 0});
      s = Sums{t, temp, rate, 0, 0, 0};
    }
    all.back().rows += 1;
    s.st += t - s.t_ref;
    s.stemp += temp - s.temp_ref;
    s.srate += rate - s.rate_ref;
  }
  close();
  std::size_t fullest = 0;
  for (const TimeBin& b : all) fullest = std::max(fullest, b.rows);
  std::vector<TimeBin> kept;
  for (const TimeBin& b : all) {
    if (2 * b.rows >= fullest) kept.push_back(b);
  }
  if (dropped != nullptr) *dropped = all.size() - kept.size();
  return kept;
}

namespace {

/// How much correlated bins widen the slope's variance over the independent
/// bins' formula: 1 + 2 sum_k r_e(k) r_T(k), r_e and r_T the lag-k
/// autocorrelations of the residuals and of the centred temperatures (the
/// variance of sum dT_i e_i / S_TT when both series are stationary). The
/// sum stops before the first lag where r_e is no longer positive (past it
/// the estimates are noise) and at n / 4; it is at least 1.
double slope_variance_inflation(const std::vector<TimeBin>& bins, double mt, double mr, double k) {
  const std::size_t n = bins.size();
  std::vector<double> e(n), d(n);
  double see = 0, sdd = 0;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = bins[i].temp_c - mt;
    e[i] = (bins[i].rate_dps - mr) - k * d[i];
    see += e[i] * e[i];
    sdd += d[i] * d[i];
  }
  if (!(see > 0.0) || !(sdd > 0.0)) return 1.0;
  double inflation = 1.0;
  for (std::size_t lag = 1; lag <= n / 4; ++lag) {
    double ce = 0, cd = 0;
    for (std::size_t i = lag; i < n; ++i) {
      ce += e[i] * e[i - lag];
      cd += d[i] * d[i - lag];
    }
    const double re = ce / see;
    if (!(re > 0.0)) break;
    inflation += 2.0 * re * (cd / sdd);
  }
  return std::max(1.0, inflation);
}

}  // namespace

Result<TemperatureFit> fit_temperature_coefficient(std::span<const double> t_s,
                                                   std::span<const double> temp_c,
                                                   std::span<const double> rate_dps,
                                                   const TemperatureFitOptions& options) {
  if (rate_dps.empty()) return make_error(Errc::invalid_argument, "no rate to fit against the temperature");
  if (!(options.min_range_c >= 0.0)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("minimum temperature range {} C is not >= 0", options.min_range_c));
  }
  TemperatureFit f;
  auto bins = bin_by_time(t_s, temp_c, rate_dps, options.bin_s, &f.bins_dropped);
  if (!bins) return std::move(bins).error();
  if (bins->size() < 3) {
    return make_error(Errc::too_few_points,
                      fmt::format("{} usable bin{} of {:g} s: the fit needs at least 3 (record longer, or "
                                  "give shorter bins)",
                                  bins->size(), bins->size() == 1 ? "" : "s", options.bin_s));
  }
  f.bins = bins->size();
  double mt = 0, mr = 0;
  f.temp_min_c = f.temp_max_c = bins->front().temp_c;
  for (const TimeBin& b : *bins) {
    mt += b.temp_c;
    mr += b.rate_dps;
    f.rows += b.rows;
    f.temp_min_c = std::min(f.temp_min_c, b.temp_c);
    f.temp_max_c = std::max(f.temp_max_c, b.temp_c);
  }
  const double n = static_cast<double>(f.bins);
  mt /= n;
  mr /= n;
  double stt = 0, str = 0, srr = 0;
  for (const TimeBin& b : *bins) {
    const double dt = b.temp_c - mt, dr = b.rate_dps - mr;
    stt += dt * dt;
    str += dt * dr;
    srr += dr * dr;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  f.resolved = f.range_c() > 0.0 && stt > 0.0 && f.range_c() >= options.min_range_c;
  if (!f.resolved) {
    f.coeff_dps_per_c = f.coeff_se_dps_per_c = f.intercept_dps = f.r2 = f.se_inflation = kNaN;
    return f;
  }
  f.coeff_dps_per_c = str / stt;
  f.intercept_dps = mr - f.coeff_dps_per_c * mt;
  double ss_res = 0;  // from the residuals themselves, not srr - k * str (no cancellation)
  for (const TimeBin& b : *bins) {
    const double e = (b.rate_dps - mr) - f.coeff_dps_per_c * (b.temp_c - mt);
    ss_res += e * e;
  }
  f.r2 = srr > 0.0 ? std::clamp(1.0 - ss_res / srr, 0.0, 1.0) : 1.0;
  f.se_inflation = slope_variance_inflation(*bins, mt, mr, f.coeff_dps_per_c);
  f.coeff_se_dps_per_c = std::sqrt(ss_res / (n - 2.0) / stt * f.se_inflation);
  return f;
}

}  // namespace gyro
