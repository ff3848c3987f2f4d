// The noise type of each Allan point from the fitted terms (see
// gyro/allan_noise_from_fit.h).
#include "gyro/allan_noise_from_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "allan_noise_id.h"

namespace gyro {

PowerLawNoise noise_of_term(NoiseTerm term) noexcept {
  switch (term) {
    case NoiseTerm::quantization:
      return PowerLawNoise::white_phase;
    case NoiseTerm::angle_random_walk:
      return PowerLawNoise::white_rate;
    case NoiseTerm::bias_instability:
    case NoiseTerm::gauss_markov:
      return PowerLawNoise::flicker_rate;
    case NoiseTerm::rate_random_walk:
    case NoiseTerm::rate_ramp:
      break;
  }
  return PowerLawNoise::random_walk_rate;
}

PowerLawNoise gauss_markov_noise(double tau_s, double t_s) noexcept {
  if (!(std::isfinite(tau_s) && tau_s > 0.0 && std::isfinite(t_s) && t_s > 0.0))
    return PowerLawNoise::flicker_rate;
  // Local slope of the Allan variance over +-5 % in tau (unit sd: any sd).
  const NoiseTerms unit{0, 0, 0, 0, 0, {1.0, t_s}};
  const auto avar = [&](double tau) {
    const double a = noise_term_adev(unit, NoiseTerm::gauss_markov, tau);
    return a * a;
  };
  const double mu = std::log(avar(tau_s * 1.05) / avar(tau_s / 1.05)) / (2.0 * std::log(1.05));
  if (mu > 0.5) return PowerLawNoise::random_walk_rate;
  if (mu < -0.5) return PowerLawNoise::white_rate;
  return PowerLawNoise::flicker_rate;
}

std::optional<NoiseTerm> dominant_term(const NoiseTerms& terms, double tau_s) noexcept {
  if (!(std::isfinite(tau_s) && tau_s > 0.0)) return std::nullopt;
  std::optional<NoiseTerm> best;
  double best_var = 0;
  for (std::size_t k = 0; k < kNoiseTermCount; ++k) {
    const auto term = static_cast<NoiseTerm>(k);
    const double a = noise_term_adev(terms, term, tau_s);
    // Strictly greater: a tie keeps the shorter term.
    if (std::isfinite(a) && a * a > best_var) {
      best_var = a * a;
      best = term;
    }
  }
  return best;
}

Result<void> set_noise_from_fit(AllanCurve& curve, const NoiseTerms& terms,
                                const NoiseFitOptions& fit_options) {
  if (curve.segment_points.empty())
    return make_error(
        Errc::invalid_argument,
        "the curve has no segment sizes to compute EDFs from (make it with allan_from_rate or a "
        "peer)");
  if (!(curve.confidence > 0.0 && curve.confidence < 1.0))
    return make_error(Errc::invalid_argument,
                      fmt::format("the curve's confidence must be in (0, 1), got {}", curve.confidence));
  bool any = false;
  for (const double v : noise_term_values(terms)) {
    if (!(std::isfinite(v) && v >= 0.0))
      return make_error(Errc::invalid_argument,
                        fmt::format("noise terms must be finite and >= 0, got {}", v));
    any = any || v > 0.0;
  }
  if (!any)
    return make_error(Errc::invalid_argument, "every noise term is 0: the fit says nothing about the noise");
  if (!terms.gauss_markov.valid())
    return make_error(
        Errc::invalid_argument,
        fmt::format("a Gauss-Markov bias needs a correlation time > 0, got {} s", terms.gauss_markov.tau_s));
  // The fit's window: its first and last tau (fit_noise_terms' selection).
  double first = 0, last = 0;
  for (const AllanPoint& pt : curve.points) {
    if (!fit_options.in_window(pt.tau_s)) continue;
    if (first == 0) first = pt.tau_s;
    last = pt.tau_s;
  }
  if (!(first > 0.0))
    return make_error(Errc::invalid_argument, fmt::format("no curve tau in the fit's window {} .. {} s",
                                                          fit_options.tau_min_s, fit_options.tau_max_s));
  for (AllanPoint& pt : curve.points) {
    // Outside the window the nearest fitted tau's type (see the header);
    // min/max rather than std::clamp, which a curve not in tau order would
    // give first > last.
    // Some term > 0, so there is one at any tau > 0.
    const double tau = std::min(std::max(pt.tau_s, first), last);
    if (const auto term = dominant_term(terms, tau))
      pt.noise = *term == NoiseTerm::gauss_markov ? gauss_markov_noise(tau, terms.gauss_markov.tau_s)
                                                  : noise_of_term(*term);
    detail::set_edf_and_interval(pt, curve.segment_points, curve.confidence);
  }
  return {};
}

}  // namespace gyro
