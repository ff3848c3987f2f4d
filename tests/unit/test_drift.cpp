// drift: the drift error is |yaw - target|.
#include "gyro/drift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

TEST(Drift, PositiveYawWithZeroTargetIsTheYaw) {
  // setup
  const double yaw_deg = 0.125;
  // act
  const double e = gyro::drift_error_deg(yaw_deg);
  // check
  EXPECT_EQ(e, 0.125);
}

TEST(Drift, NegativeYawCountsAsPositiveError) {
  const double yaw_deg = -0.375;
  const double e = gyro::drift_error_deg(yaw_deg);
  EXPECT_EQ(e, 0.375);
}

TEST(Drift, ErrorIsMeasuredFromTheTarget) {
  const double below = gyro::drift_error_deg(89.5, 90.0);
  const double above = gyro::drift_error_deg(90.25, 90.0);
  const double on = gyro::drift_error_deg(-45.0, -45.0);
  EXPECT_EQ(below, 0.5);
  EXPECT_EQ(above, 0.25);
  EXPECT_EQ(on, 0.0);
  EXPECT_FALSE(std::signbit(on)) << "no negative zero";
}

TEST(Drift, NonFiniteInputStaysNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(gyro::drift_error_deg(nan)));
  EXPECT_EQ(gyro::drift_error_deg(-inf), inf);
}

}  // namespace
