// gyro/filter_bend.h: where a sensor's low-pass filter bends the Allan
// curve of its white rate noise, and whether a noise fit read a bent curve.
//
// Below a few times the filter's time constant the curve of white noise is
// flat, a shape no IEEE 952 term has: a fit that starts at
// filter_bend_tau_s() reads N and B right, and check_short_tau_end() tells,
// without the filter's bandwidth, a fit that did not. The closed forms:
// docs/allan.md, "The sensor's filter".
//
//   const double tau_min = gyro::filter_bend_tau_s(98.0);  // DLPF_CFG 2: 0.0966 s
//   opt.tau_min_s = std::max(opt.tau_min_s, tau_min);
//   auto fit = gyro::fit_noise_terms(curve->points, opt);
//   gyro::FitCheck check = gyro::check_short_tau_end(curve->points, *fit, opt);
//   if (!check.reliable) warn(check.reason);
#pragma once

#include <span>
#include <string>

#include "gyro/allan.h"
#include "gyro/noise_terms.h"

namespace gyro {

/// The default tolerance of filter_bend_tau_s(): the filtered ADEV may lie
/// this fraction below N / sqrt(tau) at the bound and above it.
inline constexpr double kFilterBendTolerance = 0.02;

/// Time constant of a first-order low-pass of equivalent noise bandwidth
/// `bandwidth_hz` (> 0): 1 / (4 B), s (corner 2B/pi, T = 1 / (2 pi corner)).
/// NaN for a bandwidth that is not > 0 and finite.
double first_order_time_constant_s(double bandwidth_hz) noexcept;

/// The ADEV of first-order-filtered white noise over the unfiltered one,
/// N / sqrt(tau), at tau_s > 0: sqrt(1 - (T / (2 tau)) (3 - 4 e^(-tau/T) +
/// e^(-2 tau/T))), T = first_order_time_constant_s(bandwidth_hz); in (0, 1),
/// rising to 1. NaN for tau_s or bandwidth_hz not > 0 and finite.
double filtered_white_adev_ratio(double tau_s, double bandwidth_hz) noexcept;

/// The tau (s) above which the filtered ADEV is within `tolerance` (in
/// (0, 1)) of N / sqrt(tau): about 9.47 / B at 2 % (0.0966 s at 98 Hz), where
/// a fit of the IEEE 952 terms may start. NaN for a bandwidth or tolerance
/// out of range.
double filter_bend_tau_s(double bandwidth_hz, double tolerance = kFilterBendTolerance) noexcept;

/// The white level of the filter's output read every tau0_s (> 0) seconds
/// (point-sampled, so its noise above the Nyquist rate aliases) over the
/// filter's own N: sqrt(x coth x), x = tau0 / (2 T) = 2 B tau0 (1
/// for tau0 << T; 1.14 for 98 Hz read every 5 ms). NaN for bad arguments.
double point_sampled_white_factor(double bandwidth_hz, double tau0_s) noexcept;

/// The Allan variance of the filter's white output read every tau0_s, at
/// tau_s (a multiple of tau0_s, >= tau0_s), over its long-tau asymptote
/// W^2 / tau (W = N point_sampled_white_factor(bandwidth_hz, tau0_s)): the
/// exact value for the sampled series (an AR(1) series, autocorrelation
/// e^(-tau0/T) per sample; docs/allan.md), in (0, 1], rising to 1 above
/// the bend. 1 for tau0 >> T (independent samples); NaN for arguments not
/// > 0 and finite.
double sampled_filtered_white_avar_shape(double tau_s, double bandwidth_hz, double tau0_s) noexcept;

/// Thresholds of check_short_tau_end().
struct FitCheckOptions {
  /// The curve's short-tau end may fall this much less steeply (in log-log
  /// slope) than the fitted model there before the fit is unreliable.
  double max_slope_excess = 0.15;
  /// A reduced chi^2 above this marks the fit unreliable.
  double max_reduced_chi2 = 20.0;
};

/// Whether a fit's terms describe the curve it was fitted to.
struct FitCheck {
  bool reliable = true;
  /// Why not (one sentence, no remedy), empty when reliable.
  std::string reason;
  /// The short-tau end's log-log slope, the curve's and the model's (NaN
  /// when fewer than 3 points of the window span a factor 2 in tau).
  double curve_slope = 0;
  double model_slope = 0;
};

/// Checks `fit` against the points of `curve` inside the fit's window
/// (`options.tau_min_s`..`tau_max_s`, as the fit was given): the curve's
/// short-tau end (the window's points up to 4 times its first tau, at
/// least 3 and a factor 2 in tau) must fall as steeply as the fitted model
/// there (within FitCheckOptions::max_slope_excess), and the reduced chi^2
/// must stay below FitCheckOptions::max_reduced_chi2. Points with a
/// non-positive tau or ADEV are skipped.
FitCheck check_short_tau_end(std::span<const AllanPoint> curve, const NoiseFit& fit,
                             const NoiseFitOptions& options, const FitCheckOptions& check = {});

}  // namespace gyro
