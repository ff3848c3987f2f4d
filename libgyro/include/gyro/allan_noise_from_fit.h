// gyro/allan_noise_from_fit.h: the noise type of each Allan point (the
// assumption its EDF and confidence interval rest on) taken from the IEEE
// 952 terms and the Gauss-Markov bias fitted to the curve, instead of the
// curve's own local slope, which misleads where something else shapes the
// curve (a low-pass filter's flat start reads as flicker rate). Each point
// takes the type of the term that dominates the model there. The rules and
// why: docs/allan.md, "The noise column".
//
//   auto curve = gyro::allan_from_rate(rate_dps, 0.001);
//   auto fit = gyro::fit_noise_terms(curve->points, fit_options);
//   if (auto r = gyro::set_noise_from_fit(*curve, fit->terms, fit_options); !r) return fail(r.error());
//   // curve->points[i].noise, .edf, .ci_low_dps, .ci_high_dps now follow the fit
#pragma once

#include <optional>

#include "gyro/allan.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace gyro {

/// The power-law noise type an IEEE term is: quantisation white_phase, angle
/// random walk white_rate, bias instability flicker_rate, rate random walk
/// random_walk_rate, and the rate ramp random_walk_rate too (a deterministic
/// drift has no power-law EDF; random walk is what its slope +1 maps to in
/// noise_from_adev_slope, and the type of the widest interval). For the
/// Gauss-Markov bias, its peak's (flicker rate: use gauss_markov_noise at a
/// tau).
PowerLawNoise noise_of_term(NoiseTerm term) noexcept;

/// The type of a Gauss-Markov bias of correlation time t_s at tau_s, from
/// its Allan variance's local log-log slope mu: random_walk_rate for
/// mu > 1/2, white_rate for mu < -1/2, flicker_rate between (and for
/// arguments not finite and > 0).
PowerLawNoise gauss_markov_noise(double tau_s, double t_s) noexcept;

/// The term contributing most to the model's Allan variance at tau_s (the
/// shorter term on an exact tie); nullopt when tau_s is not finite and > 0,
/// or no term is finite and > 0.
std::optional<NoiseTerm> dominant_term(const NoiseTerms& terms, double tau_s) noexcept;

/// Sets every point's noise to noise_of_term(dominant_term(terms, tau)) (or
/// gauss_markov_noise where the Gauss-Markov bias dominates), tau
/// clamped to the fit's window (the first and last curve taus inside
/// `fit_options`' [tau_min_s, tau_max_s], the points fit_noise_terms used;
/// its other members are not read), and recomputes the point's edf
/// (allan_edf summed over curve.segment_points) and its interval at
/// curve.confidence, as allan_from_rate() computes them. `terms` should be
/// the fit to this curve over that window, `curve` from allan_from_rate() or
/// a peer (segment_points and confidence filled in). Fails with
/// invalid_argument, the curve unchanged, when segment_points is empty,
/// confidence is not in (0, 1), no point lies in the window, a term is
/// negative or not finite, or every term is 0.
Result<void> set_noise_from_fit(AllanCurve& curve, const NoiseTerms& terms,
                                const NoiseFitOptions& fit_options = {});

}  // namespace gyro
