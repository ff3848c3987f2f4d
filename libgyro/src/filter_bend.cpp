// Where a first-order filter bends the Allan curve (see gyro/filter_bend.h;
// the derivation is in docs/allan.md, "The sensor's filter").
#include "gyro/filter_bend.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

namespace gyro {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Least-squares slope of ln y on ln x.
double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log(x[i]) - mx;
    sxy += dx * (std::log(y[i]) - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

}  // namespace

double first_order_time_constant_s(double bandwidth_hz) noexcept {
  return positive(bandwidth_hz) ? 1.0 / (4.0 * bandwidth_hz) : kNaN;
}

double filtered_white_adev_ratio(double tau_s, double bandwidth_hz) noexcept {
  if (!positive(tau_s) || !positive(bandwidth_hz)) return kNaN;
  const double x = tau_s / first_order_time_constant_s(bandwidth_hz);
  // For small x the bracket cancels: its series, 1 - (3 - 4e^-x + e^-2x)/(2x) = x/3 - x^2/12 + ...
  const double r =
      x < 1e-4 ? x / 3.0 - x * x / 12.0 : 1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x);
  return std::sqrt(r);
}

double filter_bend_tau_s(double bandwidth_hz, double tolerance) noexcept {
  if (!positive(bandwidth_hz) || !(tolerance > 0.0 && tolerance < 1.0)) return kNaN;
  // The ratio rises monotonically in tau: bisect on a log scale between
  // 1e-3 T (ratio ~0.02) and 1e6 T (ratio 1 - 7.5e-7).
  const double t = first_order_time_constant_s(bandwidth_hz);
  double lo = 1e-3 * t, hi = 1e6 * t;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    (1.0 - filtered_white_adev_ratio(mid, bandwidth_hz) > tolerance ? lo : hi) = mid;
  }
  return hi;
}

double point_sampled_white_factor(double bandwidth_hz, double tau0_s) noexcept {
  if (!positive(bandwidth_hz) || !positive(tau0_s)) return kNaN;
  // Samples of a process with autocovariance s^2 e^(-|t|/T), s^2 = N^2 / (2T):
  // their long-run variance per sample is s^2 coth(tau0 / 2T), so the white
  // level (density^2 = that times tau0) is N^2 x coth x, x = tau0 / 2T.
  const double x = tau0_s / (2.0 * first_order_time_constant_s(bandwidth_hz));
  if (x < 1e-6) return 1.0;
  return std::sqrt(x / std::tanh(x));
}

double sampled_filtered_white_avar_shape(double tau_s, double bandwidth_hz, double tau0_s) noexcept {
  if (!positive(tau_s) || !positive(bandwidth_hz) || !positive(tau0_s)) return kNaN;
  // The means of m samples of an AR(1) series (autocorrelation r^|j|):
  // Var - Cov of neighbours = [m (1+r)/(1-r) - r (1-r^m)(3-r^m)/(1-r)^2] / m^2
  // in units of the samples' variance, over the asymptote (1+r) / ((1-r) m):
  // 1 - r (1 - r^m)(3 - r^m) / (m (1 - r)(1 + r)), with expm1 keeping the
  // differences exact for r near 1 (tau0 << T).
  const double d = tau0_s / first_order_time_constant_s(bandwidth_hz);
  const double m = tau_s / tau0_s;
  const double r = std::exp(-d), rm = std::exp(-m * d);
  const double one_minus_r = -std::expm1(-d), one_minus_rm = -std::expm1(-m * d);
  if (one_minus_r == 0.0) return kNaN;  // no usable tau0
  return 1.0 - r * one_minus_rm * (3.0 - rm) / (m * one_minus_r * (1.0 + r));
}

FitCheck check_short_tau_end(std::span<const AllanPoint> curve, const NoiseFit& fit,
                             const NoiseFitOptions& options, const FitCheckOptions& check) {
  FitCheck out;
  out.curve_slope = out.model_slope = kNaN;
  std::vector<double> tau, adev, model;
  for (const AllanPoint& p : curve) {
    if (!positive(p.tau_s) || !positive(p.adev_dps)) continue;
    if (p.tau_s < options.tau_min_s || p.tau_s > options.tau_max_s) continue;
    if (!tau.empty() && p.tau_s > 4.0 * tau.front() && tau.size() >= 3) break;
    tau.push_back(p.tau_s);
    adev.push_back(p.adev_dps);
    model.push_back(noise_model_adev(fit.terms, p.tau_s, options.white_filter));
  }
  std::vector<std::string> why;
  bool model_ok = true;
  for (double m : model) model_ok = model_ok && positive(m);
  if (tau.size() >= 3 && tau.back() >= 2.0 * tau.front() && model_ok) {
    out.curve_slope = log_slope(tau, adev);
    out.model_slope = log_slope(tau, model);
    if (out.curve_slope - out.model_slope > check.max_slope_excess) {
      why.push_back(fmt::format(
          "the curve's short-tau end ({:.3g} .. {:.3g} s) falls with slope {:.2f}, the fitted terms say "
          "{:.2f} (a low-pass filter's flat start read as noise terms)",
          tau.front(), tau.back(), out.curve_slope, out.model_slope));
    }
  }
  if (fit.reduced_chi2 > check.max_reduced_chi2) {
    why.push_back(fmt::format("the reduced chi^2 of the fit is {:.3g} (the terms do not describe the curve)",
                              fit.reduced_chi2));
  }
  if (!why.empty()) {
    out.reliable = false;
    for (std::size_t i = 0; i < why.size(); ++i) out.reason += (i ? "; " : "") + why[i];
  }
  return out;
}

}  // namespace gyro
