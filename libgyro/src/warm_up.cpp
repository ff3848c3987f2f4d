// warm_up: the warm-up curve of the die temperature and the wait before
// calibrating (see gyro/warm_up.h).
#include "gyro/warm_up.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "gyro/temperature_fit.h"

namespace gyro {
namespace {

/// T_final and A for one tau (linear least squares in 1 and exp(-t/tau)),
/// and the sum of squared residuals.
struct LinearPart {
  double final_c = 0, amplitude_c = 0, ss = std::numeric_limits<double>::infinity();
};

LinearPart solve(const std::vector<TimeBin>& bins, double t0, double tau) {
  const double n = static_cast<double>(bins.size());
  double me = 0, mT = 0;
  std::vector<double> e(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) {
    e[i] = std::exp(-(bins[i].t_mean_s - t0) / tau);
    me += e[i];
    mT += bins[i].temp_c;
  }
  me /= n;
  mT /= n;
  double see = 0, seT = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    see += (e[i] - me) * (e[i] - me);
    seT += (e[i] - me) * (bins[i].temp_c - mT);
  }
  LinearPart p;
  if (!(see > 0.0)) return p;  // exp(-t/tau) flat over the bins: tau useless
  p.amplitude_c = seT / see;
  p.final_c = mT - p.amplitude_c * me;
  p.ss = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double r = bins[i].temp_c - (p.final_c + p.amplitude_c * e[i]);
    p.ss += r * r;
  }
  return p;
}

}  // namespace

Result<WarmUp> fit_warm_up(std::span<const double> t_s, std::span<const double> temp_c,
                           const WarmUpOptions& options) {
  if (!(options.tolerance_c > 0.0) || !std::isfinite(options.tolerance_c)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("warm-up tolerance {} C is not a positive number", options.tolerance_c));
  }
  auto bins = bin_by_time(t_s, temp_c, {}, options.bin_s);
  if (!bins) return std::move(bins).error();
  if (bins->size() < 4) {
    return make_error(
        Errc::too_few_points,
        fmt::format("{} usable bin{} of {:g} s of temperature: the warm-up fit needs at least 4 "
                    "(record longer, or give shorter bins)",
                    bins->size(), bins->size() == 1 ? "" : "s", options.bin_s));
  }
  // Times from the record's first row (the first bin starts there).
  const double t0 = bins->front().t_start_s;
  const double span_s = bins->back().t_mean_s - t0;
  const double lo = std::log(options.bin_s / 4.0);
  const double hi = std::log(std::max(span_s, options.bin_s) * 1000.0);
  constexpr int kScan = 240;
  int best = 0;
  double best_ss = std::numeric_limits<double>::infinity();
  auto at = [&](int i) { return lo + (hi - lo) * static_cast<double>(i) / kScan; };
  for (int i = 0; i <= kScan; ++i) {
    const double ss = solve(*bins, t0, std::exp(at(i))).ss;
    if (ss < best_ss) {
      best_ss = ss;
      best = i;
    }
  }
  // Golden-section search on log tau between the scan's neighbours of the best.
  double a = at(std::max(best - 1, 0)), b = at(std::min(best + 1, kScan));
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = solve(*bins, t0, std::exp(c)).ss, fd = solve(*bins, t0, std::exp(d)).ss;
  for (int it = 0; it < 80; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = solve(*bins, t0, std::exp(c)).ss;
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = solve(*bins, t0, std::exp(d)).ss;
    }
  }
  double log_tau = (a + b) / 2.0;
  LinearPart p = solve(*bins, t0, std::exp(log_tau));
  if (!(p.ss <= best_ss)) {  // the refinement found nothing better than the scan's point
    log_tau = at(best);
    p = solve(*bins, t0, std::exp(log_tau));
  }
  WarmUp w;
  w.bins = bins->size();
  w.record_s = span_s;
  if (!std::isfinite(p.ss)) {  // no tau fits (never with >= 4 distinct bin times): a flat curve
    p = LinearPart{};
    double m = 0;
    for (const TimeBin& bin : *bins) m += bin.temp_c;
    p.final_c = m / static_cast<double>(bins->size());
    p.ss = 0;
    for (const TimeBin& bin : *bins) p.ss += (bin.temp_c - p.final_c) * (bin.temp_c - p.final_c);
  }
  w.final_c = p.final_c;
  w.amplitude_c = p.amplitude_c;
  w.tau_s = std::exp(log_tau);
  w.residual_rms_c = std::sqrt(p.ss / static_cast<double>(bins->size()));
  w.settling_seen = best < kScan - 1;
  double spread = 0;  // the farthest any bin is from the last one
  for (const TimeBin& bin : *bins) spread = std::max(spread, std::fabs(bin.temp_c - bins->back().temp_c));
  w.settled_from_start = spread <= options.tolerance_c;
  if (w.settled_from_start) {
    w.wait_s = 0.0;
  } else if (!w.settling_seen) {
    w.wait_s = std::numeric_limits<double>::quiet_NaN();
  } else {
    w.wait_s = std::fabs(w.amplitude_c) > options.tolerance_c
                   ? w.tau_s * std::log(std::fabs(w.amplitude_c) / options.tolerance_c)
                   : 0.0;
  }
  w.within_record = w.wait_s <= w.record_s;  // false for NaN
  return w;
}

Result<BiasWarmUp> fit_warm_up_for_bias(const TemperatureRecord& record, double bias_tolerance_dps,
                                        const WarmUpOptions& options, const TemperatureFitOptions& fit) {
  if (!(bias_tolerance_dps > 0.0) || !std::isfinite(bias_tolerance_dps)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("bias tolerance {} deg/s is not a positive number", bias_tolerance_dps));
  }
  if (record.axes.empty()) {
    return make_error(
        Errc::invalid_argument,
        fmt::format("{}: no gyro column: a bias tolerance needs the rates (gx_dps, gy_dps, gz_dps)",
                    record.source));
  }
  BiasWarmUp out;
  double range_c = 0;
  for (std::size_t k = 0; k < record.axes.size(); ++k) {
    auto f = fit_temperature_coefficient(record.t_s, record.temp_c, record.rate_dps[k], fit);
    if (!f)
      return make_error(f.error().code,
                        fmt::format("{}: {}: {}", record.source, record.axes[k], f.error().message));
    range_c = f->range_c();
    if (f->resolved && (out.axis.empty() || std::fabs(f->coeff_dps_per_c) > std::fabs(out.coeff_dps_per_c))) {
      out.axis = record.axes[k];
      out.coeff_dps_per_c = f->coeff_dps_per_c;
    }
  }
  if (out.axis.empty()) {
    return make_error(
        Errc::not_found,
        fmt::format("{}: no axis has a resolved temperature coefficient (the die covered {:.3g} C, "
                    "at least {:g} C needed): give a temperature tolerance instead",
                    record.source, range_c, fit.min_range_c));
  }
  // k = 0: the bias ignores the die, any temperature is within tolerance
  // (the largest finite tolerance makes fit_warm_up's wait 0).
  out.tolerance_c = bias_tolerance_dps / std::fabs(out.coeff_dps_per_c);
  WarmUpOptions o = options;
  o.tolerance_c = std::isfinite(out.tolerance_c) ? out.tolerance_c : std::numeric_limits<double>::max();
  auto w = fit_warm_up(record.t_s, record.temp_c, o);
  if (!w) return make_error(w.error().code, fmt::format("{}: {}", record.source, w.error().message));
  out.warm_up = *w;
  return out;
}

}  // namespace gyro
