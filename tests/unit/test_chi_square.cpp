// test_chi_square.cpp: chi-squared quantiles and the regularised incomplete
// gamma function against scipy (tests/fixtures/allan/make_reference.py) and
// printed tables.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "gyro/chi_square.h"
#include "reference_csv.h"

namespace {

using gyro::testdata::read_reference_csv;

TEST(ChiSquare, QuantileMatchesScipy) {
  const auto rows = read_reference_csv("chi2_reference.csv");
  ASSERT_GT(rows.size(), 90u);
  for (const auto& row : rows) {
    const double p = std::stod(row[0]), dof = std::stod(row[1]), want = std::stod(row[2]);
    auto got = gyro::chi2_quantile(p, dof);
    ASSERT_TRUE(got) << got.error().message;
    EXPECT_NEAR(*got / want, 1.0, 1e-9) << "p=" << p << " dof=" << dof;
  }
}

TEST(ChiSquare, IncompleteGammaIsContinuousWhereTheMethodChanges) {
  // Series/continued fraction below a = 1e5, Temme's expansion above.
  for (double dz : {-3.0, -1.0, 0.0, 0.5, 2.0}) {
    const double below = 1e5 * (1.0 - 1e-15), above = 1e5 * (1.0 + 1e-15);  // dP/da is ~1e-5
    const double x = 1e5 + dz * std::sqrt(1e5);
    EXPECT_NEAR(gyro::regularized_gamma_p(below, x), gyro::regularized_gamma_p(above, x), 1e-12) << "x=" << x;
  }
}

TEST(ChiSquare, IncompleteGammaMatchesScipy) {
  const auto rows = read_reference_csv("gamma_reference.csv");
  ASSERT_GT(rows.size(), 30u);
  for (const auto& row : rows) {
    const double a = std::stod(row[0]), x = std::stod(row[1]), want = std::stod(row[2]);
    EXPECT_NEAR(gyro::regularized_gamma_p(a, x) / want, 1.0, 1e-12) << "a=" << a << " x=" << x;
  }
}

TEST(ChiSquare, QuantileKnownTableValues) {
  // Printed tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4).
  EXPECT_NEAR(*gyro::chi2_quantile(0.95, 1), 3.841, 5e-4);
  EXPECT_NEAR(*gyro::chi2_quantile(0.05, 10), 3.940, 5e-4);
  EXPECT_NEAR(*gyro::chi2_quantile(0.99, 30), 50.892, 5e-4);
  EXPECT_NEAR(*gyro::chi2_quantile(0.5, 2), 2.0 * std::log(2.0), 1e-12);  // exponential median
}

TEST(ChiSquare, QuantileRejectsItsDomain) {
  EXPECT_FALSE(gyro::chi2_quantile(0.0, 3));
  EXPECT_FALSE(gyro::chi2_quantile(1.0, 3));
  EXPECT_FALSE(gyro::chi2_quantile(0.5, 0));
  EXPECT_FALSE(gyro::chi2_quantile(0.5, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(gyro::chi2_quantile(0.5, -1).error().code, gyro::Errc::invalid_argument);
}

}  // namespace
