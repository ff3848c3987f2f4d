// gyro/allan_noise_from_fit.h: the noise type of each Allan point (the
// assumption its EDF and confidence interval rest on) taken from the IEEE
// 952 terms and the Gauss-Markov bias fitted to the curve, instead of the
// curve's own local slope.
//
// allan_from_rate() and its peers type each point from the smoothed local
// log-log slope (AllanOptions::auto_noise). Where something other than the
// five terms shapes the curve, the slope misleads: the flat short-tau end of
// a low-pass-filtered stream (a 98 Hz DLPF read every 1 ms) has slope ~0 and
// is typed flicker rate (bias instability), though it is white rate noise
// the filter has smoothed. Once the terms are fitted, the model says which
// noise makes up the variance at each tau; here each point takes the type of
// the term that contributes most to the model's variance there, and its EDF
// (allan_edf over the curve's segments) and interval are recomputed.
//
//   quantisation Q -> white_phase, angle random walk N -> white_rate,
//   bias instability B -> flicker_rate, rate random walk K -> random_walk_rate,
//   rate ramp R -> random_walk_rate (a deterministic drift has no power-law
//   EDF; random walk is the type its slope +1 maps to in
//   noise_from_adev_slope, and the one with the fewest degrees of freedom,
//   so the widest interval). The Gauss-Markov bias takes the type of its
//   own local slope at tau (gauss_markov_noise): random walk rate on its
//   rise, flicker at its peak, white rate on its fall.
//
// The IEEE terms' slopes (-1, -1/2, 0, +1/2, +1) increase in that order, so
// among them the dominant term never goes back to a shorter one as tau
// grows: no lone types, white phase only at the short end.
//
// Points outside the fit's tau window (below a filter's bend, or outside
// --fit-tau-min/max) take the type of the nearest fitted tau: the model is
// only known inside the window, and extrapolated it misleads, e.g. a small
// quantisation term resolved above a 98 Hz filter's bend (0.1 s), grown as
// 1/tau^2, outweighs the angle random walk below 16 ms, where the curve is
// flat. So below a bend the type is the one at the window's first tau,
// normally the angle random walk: white rate, which is what filtered white
// noise is (the filter changes the level and shape, not the kind of noise).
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

/// The power-law noise type an IEEE term is (see the file comment for the
/// rate ramp); for the Gauss-Markov bias, its peak's (flicker rate: use
/// gauss_markov_noise at a tau).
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
