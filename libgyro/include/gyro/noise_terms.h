// gyro/noise_terms.h: the IEEE Std 952 noise terms of a gyro (quantisation,
// angle random walk, bias instability, rate random walk, rate ramp) and a
// Gauss-Markov bias, fitted to an Allan deviation curve, and the units people
// quote them in. The model, the units and how the fit works: docs/allan.md,
// section 3, "What the terms mean".
//
//   auto curve = gyro::allan_from_rate(rate_dps, 0.005);
//   auto fit = gyro::fit_noise_terms(curve->points);
//   if (!fit) return fail(fit.error());
//   for (const gyro::LabelledValue& v : gyro::describe(fit->terms)) print(v.label, v.value, v.unit);
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/allan.h"
#include "gyro/result.h"

namespace gyro {

/// A first-order Gauss-Markov bias (the bias instability of
/// gyro/sensor_model.h): stationary sd and correlation time, beyond IEEE
/// 952. Its Allan variance is
///   (2 sd^2 T / tau) (1 - (T / (2 tau)) (3 - 4 e^{-tau/T} + e^{-2 tau/T})),
/// a bump that rises as a rate random walk of K^2 = 2 sd^2 / T below T and
/// falls as a white noise of N^2 = 2 sd^2 T above it, peaking at 0.62 sd
/// near tau = 1.89 T. Gaussian, so the prediction's closed form takes it
/// exactly (Cov(g(s), g(u)) = sd^2 e^{-|s-u|/T}).
struct GaussMarkovBias {
  double sd_dps = 0;  ///< stationary standard deviation, deg/s (0: none)
  double tau_s = 0;   ///< correlation time, s (> 0 when sd_dps > 0)
  /// sd_dps finite and >= 0, and tau_s finite and > 0 when sd_dps > 0.
  [[nodiscard]] bool valid() const noexcept;
};

/// The five IEEE 952 terms, in deg and s units (the model at
/// noise_model_adev), and a Gauss-Markov bias beside them.
struct NoiseTerms {
  double quantization_deg = 0;            ///< Q, deg
  double angle_random_walk_dps_rthz = 0;  ///< N, deg/s/sqrt(Hz) (= deg/sqrt(s))
  double bias_instability_dps = 0;        ///< B, deg/s
  double rate_random_walk_dps_rts = 0;    ///< K, deg/s/sqrt(s) (= deg/s^2/sqrt(Hz))
  double rate_ramp_dps2 = 0;              ///< R, deg/s^2
  GaussMarkovBias gauss_markov;           ///< a correlated bias (none by default)
};

/// Index of each term in arrays of kNoiseTermCount (fit masks, standard
/// errors): the five IEEE 952 terms, then the Gauss-Markov bias (its sd).
enum class NoiseTerm : int {
  quantization = 0,
  angle_random_walk,
  bias_instability,
  rate_random_walk,
  rate_ramp,
  gauss_markov
};

/// How many NoiseTerm values there are.
inline constexpr std::size_t kNoiseTermCount = 6;

/// Each term's value in NoiseTerm order, in its own unit: quantization_deg,
/// angle_random_walk_dps_rthz, bias_instability_dps,
/// rate_random_walk_dps_rts, rate_ramp_dps2 and the Gauss-Markov sd_dps
/// (its tau_s is not a term's value).
[[nodiscard]] std::array<double, kNoiseTermCount> noise_term_values(const NoiseTerms& terms) noexcept;

/// The low-pass in front of the white rate noise, when the fit knows it: a
/// first-order filter of equivalent noise bandwidth `bandwidth_hz`, its
/// output read every `tau0_s` (gyro/filter_bend.h). Below the filter's bend
/// the white term's Allan variance is then N^2 / tau times
/// sampled_filtered_white_avar_shape() instead of N^2 / tau, so the fit
/// reads N (the samples' white level, as above the bend) from the bent
/// taus too. Both 0 (the default): no filter.
struct WhiteNoiseFilter {
  double bandwidth_hz = 0;  ///< > 0 and finite when known, Hz
  double tau0_s = 0;        ///< > 0 and finite when known, s
  /// Both are set and usable.
  [[nodiscard]] bool known() const noexcept;
};

/// The model's Allan deviation at tau_s > 0 (deg/s), its white term shaped
/// by `filter` when known; NaN for tau_s <= 0. The model (IEEE 952-1997
/// annex C, plus the Gauss-Markov bias; sigma in deg/s, tau in s):
///   sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + (2 ln 2 / pi) B^2
///                + K^2 tau / 3 + R^2 tau^2 / 2 + s^2 g_T(tau).
double noise_model_adev(const NoiseTerms& terms, double tau_s, const WhiteNoiseFilter& filter = {}) noexcept;

/// The model's contribution of one term alone at tau_s (deg/s), for plotting
/// the fitted lines.
double noise_term_adev(const NoiseTerms& terms, NoiseTerm term, double tau_s) noexcept;

/// Options of the fit.
struct NoiseFitOptions {
  /// Which terms to fit (index by NoiseTerm); an unfitted term stays 0.
  /// The Gauss-Markov bias is fitted with its correlation time T scanned
  /// over the fitted taus (see fit_noise_terms); it is left out, silently,
  /// where the curve has too few points for it.
  std::array<bool, kNoiseTermCount> fit{true, true, true, true, true, true};
  double tau_min_s = 0;                                        ///< points with tau below are ignored, s
  double tau_max_s = std::numeric_limits<double>::infinity();  ///< points with tau above are ignored, s
  /// True for a tau in [tau_min_s, tau_max_s]: the taus the fit looks at.
  [[nodiscard]] bool in_window(double tau_s) const noexcept {
    return tau_s >= tau_min_s && tau_s <= tau_max_s;
  }
  /// Weight by each point's EDF (when given and > 0); otherwise every point
  /// has the same relative weight (1 / model^2).
  bool use_edf = true;
  /// The white noise's filter (unknown by default: the plain N^2 / tau).
  WhiteNoiseFilter white_filter;
  /// Keep only the terms the curve shows: a fitted term must lead the model
  /// (have the largest Allan variance of the terms) at one fitted tau at
  /// least whose point has an EDF of `lead_min_edf` or more. One that does
  /// not is not resolved (NoiseFit::not_leading) and the fit is redone
  /// without it, one such term at a time (the last term is always kept).
  /// Such a term is a small correction the curve cannot tell from the
  /// leading terms' shape error, or a shape seen only where the curve is
  /// a few degrees of freedom: e.g. a bias instability under a filtered
  /// white noise ten times the true one, or the start of a correlated
  /// bias's bump in a record a few correlation times long read as a floor
  /// or a random walk. false: every term above 0 is kept.
  bool leading_terms_only = true;
  /// The EDF a point needs to show a term (see leading_terms_only): at 20
  /// its Allan deviation is known to about 16 % (1 / sqrt(2 EDF)). Without
  /// EDFs (use_edf false, none given), or when no fitted point has this
  /// many, every fitted tau counts.
  double lead_min_edf = 20.0;
};

/// The fitted terms and how well they are known.
struct NoiseFit {
  NoiseTerms terms;                        ///< fitted values (0 when not resolved)
  /// Of each term, in its own unit (0 when not resolved); the Gauss-Markov
  /// sd's is at its fitted T.
  std::array<double, kNoiseTermCount> standard_error{};
  /// Coefficient > 0 and leading somewhere (index by NoiseTerm).
  std::array<bool, kNoiseTermCount> resolved{};
  /// Not resolved because it led the model at no fitted tau known well
  /// enough (NoiseFitOptions::leading_terms_only).
  std::array<bool, kNoiseTermCount> not_leading{};
  /// Why the Gauss-Markov bias was left out, when selected and the fit
  /// alone would have kept it (empty otherwise; its zero coefficient and
  /// not_leading say the rest): its best T lay at the end of the scanned
  /// range (the curve shows a rise or a fall, not a bump: a rate random
  /// walk or a white noise, which the IEEE terms then take), the model did
  /// not fall by 10 % after the bump's peak within the fitted taus (a knee
  /// the record is too short to tell from a rate random walk), or the white
  /// noise led at no fitted tau below T (the curve's short-tau end is then
  /// a filter's bend, not a bias rising above the white noise).
  std::string gauss_markov_left_out;

  double reduced_chi2 = 0;                 ///< weighted residual sum / (points - resolved terms)
  std::size_t points_used = 0;             ///< curve points inside the tau window
};

/// Fits the terms to an Allan curve (tau_s, adev_dps, edf of each point), by
/// non-negative weighted least squares on sigma^2 (docs/allan.md, section 3).
/// A term whose coefficient ends at 0 is not resolved (value 0). The
/// standard errors are approximate (neighbouring taus are correlated).
/// With the Gauss-Markov bias selected, T is scanned on a log grid (16 per
/// decade, refined around the best) from the smallest fitted tau to a third
/// of the largest, so that the bump's peak (1.89 T) and its fall are inside
/// the curve; the T of the smallest weighted residual sum is kept.
/// Fails with too_few_points (fewer than 2 usable points, or fewer points
/// than terms to fit), invalid_argument (non-positive or non-finite tau or
/// adev, no term selected, spans of unequal length), rank_deficient (the
/// points cannot separate the terms, e.g. all at one tau).
Result<NoiseFit> fit_noise_terms(std::span<const AllanPoint> points, const NoiseFitOptions& options = {});

/// The same from plain arrays; `edf` may be empty (equal relative weights).
Result<NoiseFit> fit_noise_terms(std::span<const double> tau_s, std::span<const double> adev_dps,
                                 std::span<const double> edf, const NoiseFitOptions& options = {});

/// The terms in the units people quote.
struct NoiseTermsUserUnits {
  double angle_random_walk_deg_per_sqrt_h = 0;       ///< N * 60
  double bias_instability_deg_per_h = 0;             ///< B * 3600
  double rate_random_walk_deg_per_h_per_sqrt_h = 0;  ///< K * 3600^1.5
  double quantization_arcsec = 0;                    ///< Q * 3600
  double rate_ramp_deg_per_h2 = 0;                   ///< R * 3600^2
  double gauss_markov_sd_deg_per_h = 0;              ///< Gauss-Markov sd * 3600
  double kalibr_gyroscope_noise_density = 0;         ///< N * pi/180, rad/s/sqrt(Hz)
  double kalibr_gyroscope_random_walk = 0;           ///< K * pi/180, rad/s^2/sqrt(Hz)
};

/// Converts the terms (exact factors, see NoiseTermsUserUnits).
NoiseTermsUserUnits user_units(const NoiseTerms& terms) noexcept;

/// One value with a stable machine name, a label for a person and its unit.
struct LabelledValue {
  std::string_view name;   ///< e.g. "angle_random_walk_deg_per_sqrt_h" (JSON key)
  std::string_view label;  ///< e.g. "angle random walk (white rate noise)"
  double value = 0;        ///< in `unit`
  std::string_view unit;   ///< e.g. "deg/sqrt(h)"
};

/// Every term in every unit above, labelled, in a fixed order: the SI-ish
/// terms first, then the user units, then the two Kalibr names. The names
/// include `angle_random_walk_deg_per_sqrt_h`, `bias_instability_deg_per_h`
/// and `rate_random_walk_deg_per_h_per_sqrt_h`.
std::vector<LabelledValue> describe(const NoiseTerms& terms);

}  // namespace gyro
