// Chi-squared quantiles through the regularised incomplete gamma function
// (gyro/chi_square.h): series, continued fraction and Temme's expansion.
#include "gyro/chi_square.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gyro {
namespace {

/// x^a e^{-x} / Gamma(a), computed without the cancellation of
/// a ln x - x - lgamma(a) when a is large: with lambda = x / a it is
/// sqrt(a / 2 pi) e^{-a (lambda - 1 - ln lambda)} / Gamma*(a), Gamma*(a) =
/// e^{1/(12a) - 1/(360a^3) + 1/(1260a^5)} (Stirling, exact to 1e-16 for a >= 10).
double gamma_prefactor(double a, double x, double gln) {
  if (a < 10.0) return std::exp(-x + a * std::log(x) - gln);
  const double lm1 = x / a - 1.0;
  const double d = lm1 > -0.5 && lm1 < 1.0 ? lm1 - std::log1p(lm1) : x / a - 1.0 - std::log(x / a);
  const double a2 = a * a;
  const double stirling = 1.0 / (12.0 * a) - 1.0 / (360.0 * a * a2) + 1.0 / (1260.0 * a * a2 * a2);
  return std::sqrt(a / (2.0 * std::numbers::pi)) * std::exp(-a * d - stirling);
}

double gamma_p_series(double a, double x, double gln) {
  double ap = a, del = 1.0 / a, sum = del;
  const int max_iter = 1000 + static_cast<int>(20.0 * std::sqrt(a));
  for (int n = 0; n < max_iter; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::fabs(del) < std::fabs(sum) * 1e-16) break;
  }
  return sum * gamma_prefactor(a, x, gln);
}

double gamma_q_fraction(double a, double x, double gln) {
  // Modified Lentz evaluation of the continued fraction for Q(a, x).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  const int max_iter = 1000 + static_cast<int>(20.0 * std::sqrt(a));
  for (int i = 1; i < max_iter; ++i) {
    const double an = -static_cast<double>(i) * (static_cast<double>(i) - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-16) break;
  }
  return gamma_prefactor(a, x, gln) * h;
}

}  // namespace

namespace {

/// P(a, x) for large a by Temme's uniform asymptotic expansion (DLMF 8.12.3,
/// 8.12.9-10): P = erfc(-eta sqrt(a/2)) / 2 - R, R = e^{-a eta^2/2} /
/// sqrt(2 pi a) (c0 + c1 / a), lambda = x / a, eta^2 / 2 = lambda - 1 -
/// ln lambda. The next term is O(a^-2) relative to R: about 1e-13 of P for
/// a > 1e5. (The series and continued fraction need O(sqrt a) terms there.)
double gamma_p_temme(double a, double x) {
  const double lambda = x / a;
  const double lm1 = lambda - 1.0;
  // lambda - 1 - ln(lambda), accurate near lambda = 1.
  const double half_eta2 = lm1 - std::log1p(lm1);
  const double eta = std::copysign(std::sqrt(2.0 * std::max(0.0, half_eta2)), lm1);
  double c0 = 0, c1 = 0;
  if (std::fabs(lm1) < 1e-3) {
    c0 = -1.0 / 3.0 + eta / 12.0 - 2.0 * eta * eta / 135.0;
    c1 = -1.0 / 540.0 - eta / 288.0;
  } else {
    c0 = 1.0 / lm1 - 1.0 / eta;
    c1 = 1.0 / (eta * eta * eta) - 1.0 / (lm1 * lm1 * lm1) - 1.0 / (lm1 * lm1) - 1.0 / (12.0 * lm1);
  }
  const double r = std::exp(-a * half_eta2) / std::sqrt(2.0 * std::numbers::pi * a) * (c0 + c1 / a);
  return 0.5 * std::erfc(-eta * std::sqrt(a / 2.0)) - r;
}

}  // namespace

double regularized_gamma_p(double a, double x) noexcept {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (a > 1e5) return gamma_p_temme(a, x);
  const double gln = std::lgamma(a);
  if (x < a + 1.0) return gamma_p_series(a, x, gln);
  return 1.0 - gamma_q_fraction(a, x, gln);
}

Result<double> chi2_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0))
    return make_error(Errc::invalid_argument, fmt::format("chi2 quantile: p must be in (0, 1), got {}", p));
  if (!(dof > 0.0) || !std::isfinite(dof))
    return make_error(Errc::invalid_argument,
                      fmt::format("chi2 quantile: dof must be finite and > 0, got {}", dof));
  // Inverse of P(a, x) = p with a = dof/2, then chi2 = 2x: Halley iterations
  // from a Wilson-Hilferty start (Numerical Recipes 3rd ed., 6.2.1).
  const double a = dof / 2.0;
  const double a1 = a - 1.0;
  const double gln = std::lgamma(a);
  double lna1 = 0, afac = 0, x = 0;
  if (a > 1.0) {
    lna1 = std::log(a1);
    afac = std::exp(a1 * (lna1 - 1.0) - gln);
    const double pp = p < 0.5 ? p : 1.0 - p;
    const double t = std::sqrt(-2.0 * std::log(pp));
    double z = (2.30753 + t * 0.27061) / (1.0 + t * (0.99229 + t * 0.04481)) - t;
    if (p < 0.5) z = -z;
    x = std::max(1e-3, a * std::pow(1.0 - 1.0 / (9.0 * a) - z / (3.0 * std::sqrt(a)), 3));
  } else {
    const double t = 1.0 - a * (0.253 + a * 0.12);
    x = p < t ? std::pow(p / t, 1.0 / a) : 1.0 - std::log(1.0 - (p - t) / (1.0 - t));
  }
  for (int j = 0; j < 100; ++j) {
    if (x <= 0.0) break;
    const double err = regularized_gamma_p(a, x) - p;
    const double dens = a > 1.0 ? afac * std::exp(-(x - a1) + a1 * (std::log(x) - lna1))
                                : std::exp(-x + a1 * std::log(x) - gln);
    if (!(dens > 0.0) || !std::isfinite(dens)) break;
    const double u = err / dens;
    const double t = u / (1.0 - 0.5 * std::min(1.0, u * (a1 / x - 1.0)));
    x -= t;
    if (x <= 0.0) x = 0.5 * (x + t);
    if (std::fabs(t) < 1e-14 * x) break;
  }
  if (!(x > 0.0) || !std::isfinite(x))
    return make_error(Errc::invalid_argument,
                      fmt::format("chi2 quantile did not converge for p = {}, dof = {}", p, dof));
  return 2.0 * x;
}

}  // namespace gyro
