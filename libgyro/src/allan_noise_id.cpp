// Power-law noise types, equivalent degrees of freedom and intervals of an
// Allan curve (gyro/allan.h: noise_from_adev_slope, allan_edf; allan_noise_id.h).
#include "allan_noise_id.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gyro/chi_square.h"

namespace gyro {
namespace {

/// Local log-log slope at point i: a weighted least-squares line through the
/// points within a factor kSlopeSpan of its tau on either side (at least one
/// neighbour each side where there is one), each weighted by its number of
/// independent tau-length intervals (terms / m), so that the few noisy
/// points at the longest taus move the slope little. -0.5 when the window
/// holds one tau only.
constexpr double kSlopeSpan = 4.0;

double local_slope(const std::vector<AllanPoint>& pts, std::size_t i) {
  const std::size_t np = pts.size();
  std::size_t lo = i, hi = i;
  while (lo > 0 && (lo == i || pts[lo - 1].tau_s >= pts[i].tau_s / kSlopeSpan)) --lo;
  while (hi + 1 < np && (hi == i || pts[hi + 1].tau_s <= pts[i].tau_s * kSlopeSpan)) ++hi;
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t j = lo; j <= hi; ++j) {
    if (!(pts[j].adev_dps > 0.0)) continue;
    const double w = static_cast<double>(pts[j].terms) / static_cast<double>(pts[j].m);
    sw += w;
    sx += w * std::log(pts[j].tau_s);
    sy += w * std::log(pts[j].adev_dps);
  }
  if (!(sw > 0.0)) return -0.5;
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t j = lo; j <= hi; ++j) {
    if (!(pts[j].adev_dps > 0.0)) continue;
    const double w = static_cast<double>(pts[j].terms) / static_cast<double>(pts[j].m);
    const double dx = std::log(pts[j].tau_s) - mx;
    sxx += w * dx * dx;
    sxy += w * dx * (std::log(pts[j].adev_dps) - my);
  }
  if (!(sxx > 0.0)) return -0.5;
  return sxy / sxx;
}

}  // namespace

/// The noise type of every point from the curve itself (AllanOptions::auto_noise):
///  1. the type each smoothed local slope points to (local_slope);
///  2. a type that differs from both its neighbours while they agree takes
///     theirs (no lone jumps);
///  3. white phase noise only at the short end: the ADEV of a sum of
///     power-law noises has a log-log slope that never decreases with tau
///     (ln sigma^2 is a log-sum-exp of linear functions of ln tau, so
///     convex), and -1 is the steepest any of them has, so once a longer
///     noise type has shown, a later "white phase" is a chance slope of the
///     noisy long taus, read as white rate instead. (Its EDF, about n/2 at
///     every tau, would otherwise swamp a fit with a few such points.)
void detail::identify_noise(std::vector<AllanPoint>& pts) {
  const std::size_t np = pts.size();
  std::vector<PowerLawNoise> raw(np);
  for (std::size_t i = 0; i < np; ++i) raw[i] = noise_from_adev_slope(local_slope(pts, i));
  for (std::size_t i = 0; i < np; ++i) {
    pts[i].noise = raw[i];
    if (i > 0 && i + 1 < np && raw[i - 1] == raw[i + 1]) pts[i].noise = raw[i - 1];
  }
  bool past_phase = false;
  for (AllanPoint& p : pts) {
    if (p.noise != PowerLawNoise::white_phase)
      past_phase = true;
    else if (past_phase)
      p.noise = PowerLawNoise::white_rate;
  }
}

void detail::set_edf_and_interval(AllanPoint& pt, std::span<const std::size_t> segment_points,
                                  double confidence) {
  double edf = 0;
  for (const std::size_t n : segment_points) edf += allan_edf(n, pt.m, pt.noise);
  pt.edf = edf;
  const double tail = std::min(confidence, 1.0 - confidence) / 2.0;
  auto chi_lo = chi2_quantile(tail, edf);
  auto chi_hi = chi2_quantile(1.0 - tail, edf);
  if (!chi_lo || !chi_hi || !(*chi_lo > 0.0)) {
    pt.ci_low_dps = 0.0;
    pt.ci_high_dps = std::numeric_limits<double>::infinity();
  } else {
    pt.ci_low_dps = pt.adev_dps * std::sqrt(edf / *chi_hi);
    pt.ci_high_dps = pt.adev_dps * std::sqrt(edf / *chi_lo);
  }
}

PowerLawNoise noise_from_adev_slope(double slope) noexcept {
  if (slope <= -0.75) return PowerLawNoise::white_phase;
  if (slope < -0.25) return PowerLawNoise::white_rate;
  if (slope < 0.25) return PowerLawNoise::flicker_rate;
  return PowerLawNoise::random_walk_rate;
}

namespace {

/// Greenhall's generalized autocovariance sw(t) of the phase integral
/// (Greenhall 2004 eq. 7) for discrete phase samples (F = infinity: index
/// alpha + 2, alpha the rate PSD exponent): 0 white rate, -1 flicker, -2
/// random walk.
double greenhall_sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha + 2) {
    case 2:
      return -a;
    case 1:
      return t == 0.0 ? 0.0 : t * t * std::log(a);
    default:  // 0
      return a * a * a;
  }
}

/// The Allan variance's filter applied to sw (eq. 9, d = 2): 1 -4 6 -4 1.
double greenhall_sz(double t, int alpha) {
  return 6.0 * greenhall_sw(t, alpha) - 4.0 * greenhall_sw(t - 1.0, alpha) -
         4.0 * greenhall_sw(t + 1.0, alpha) + greenhall_sw(t - 2.0, alpha) + greenhall_sw(t + 2.0, alpha);
}

/// The EDF of the overlapping ADEV at m = 1 from n phase points by
/// Greenhall's BasicSum (eqs. 10 and 13, S = 1: M = n - 2 second differences,
/// J = min(M, 3)): exact for sampled data (white rate noise: M^2 / (1.5 M -
/// 0.5)). NIST SP 1065's Table 5 has 2(N-2)/(2.3N-4.9) for flicker rate
/// noise at m = 1, under 1 whatever N is.
double greenhall_edf_m1(double n, int alpha) {
  const double big_m = n - 2.0;
  const double j_max = std::min(big_m, 3.0);
  const double z0 = greenhall_sz(0.0, alpha);
  double sum = z0 * z0 + (1.0 - j_max / big_m) * std::pow(greenhall_sz(j_max, alpha), 2);
  for (int j = 1; j < static_cast<int>(j_max); ++j) {
    sum += 2.0 * (1.0 - j / big_m) * std::pow(greenhall_sz(j, alpha), 2);
  }
  return z0 * z0 * big_m / sum;
}

}  // namespace

double allan_edf(std::size_t points, std::uint64_t m_int, PowerLawNoise noise) noexcept {
  if (m_int == 0 || points < 2 * m_int + 1) return 0.0;
  // m = 1 (the first point of every curve): Greenhall's exact sum for
  // flicker and random-walk rate noise, which Table 5 gets wrong there (white
  // rate noise keeps its formula: within 1e-4 of the exact sum from 10^4 points).
  if (m_int == 1 && (noise == PowerLawNoise::flicker_rate || noise == PowerLawNoise::random_walk_rate)) {
    return greenhall_edf_m1(static_cast<double>(points), static_cast<int>(noise));
  }
  const double n = static_cast<double>(points);
  const double m = static_cast<double>(m_int);
  double edf = 0;
  switch (noise) {
    case PowerLawNoise::white_phase:
      edf = (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m));
      break;
    case PowerLawNoise::white_rate:
      edf = (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * (4.0 * m * m / (4.0 * m * m + 5.0));
      break;
    case PowerLawNoise::flicker_phase: {
      const double a = (n - 1.0) / (2.0 * m);
      const double b = (2.0 * m + 1.0) * (n - 1.0) / 4.0;
      edf = std::exp(std::sqrt(std::log(a) * std::log(b)));
      break;
    }
    case PowerLawNoise::flicker_rate:
      edf = m_int == 1 ? 2.0 * (n - 2.0) / (2.3 * n - 4.9) : 5.0 * n * n / (4.0 * m * (n + 3.0 * m));
      break;
    case PowerLawNoise::random_walk_rate: {
      const double a = (n - 2.0) / (m * (n - 3.0) * (n - 3.0));
      edf = a * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m);
      break;
    }
  }
  // The table's formulas break down for the shortest series (e.g. n = 3 for
  // random-walk noise divides by zero): fall back to one degree of freedom.
  if (!std::isfinite(edf) || edf <= 0.0) edf = 1.0;
  return edf;
}

}  // namespace gyro
