// gyro/chi_square.h: quantiles of the chi-squared distribution, for the
// confidence intervals of Allan deviations (gyro/allan.h) and whatever else
// needs a chi-squared bound, without a statistics library.
//
//   auto x = gyro::chi2_quantile(0.95, 10.0);  // 18.307..., P(chi2_10 <= x) = 0.95
//   if (!x) fmt::print("{}\n", x.error().message);
//
// chi2_quantile() inverts the regularised incomplete gamma function
// (Halley iterations from a Wilson-Hilferty start); P(a, x) comes from its
// series or continued fraction, and from Temme's uniform expansion above
// a = 1e5. tests/unit/test_chi_square.cpp holds both to scipy's chi2.ppf and
// gammainc (1e-9 and 1e-12 relative, 0.3 <= dof <= 1.3e7).
#pragma once

#include "gyro/result.h"

namespace gyro {

/// Quantile of the chi-squared distribution: x with P(chi2_dof <= x) = p.
/// p in (0, 1), dof > 0 (not necessarily an integer). Fails with
/// invalid_argument outside that domain, or if the iteration does not
/// converge (not seen in the tested domain).
Result<double> chi2_quantile(double p, double dof);

/// Regularised lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a) for
/// a > 0, x >= 0; NaN outside that domain.
double regularized_gamma_p(double a, double x) noexcept;

}  // namespace gyro
