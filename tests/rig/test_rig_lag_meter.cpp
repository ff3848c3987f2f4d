// The rig's lag meter (apps/gyro-rig/lag_meter.h).
#include <gtest/gtest.h>

#include "lag_meter.h"

namespace gyro::rig {
namespace {

constexpr double W = LagMeter::kWindowS;

TEST(LagMeter, ConstantLagIsNoRise) {
  LagMeter m;
  for (int i = 0; i < 1000; ++i) m.add(0.001 * i, 1.7);
  EXPECT_DOUBLE_EQ(m.max_rise_s(), 0.0);
  EXPECT_DOUBLE_EQ(m.max_lag_s(), 1.7);
}

TEST(LagMeter, RiseWithinTheWindowIsMeasuredFromItsLowestPoint) {
  LagMeter m;
  m.add(0.0, 0.005);
  m.add(0.1 * W, 0.000);  // the lowest point
  m.add(0.2 * W, 0.003);
  m.add(0.9 * W, 0.012);  // 12 ms above the lowest, within the window
  EXPECT_NEAR(m.max_rise_s(), 0.012, 1e-12);
}

TEST(LagMeter, ASlowDriftCountsOnlyWhatOneWindowHolds) {
  // Falling behind 1 ms every 10 ms for 2 s: the lag reaches 200 ms, but
  // within one window it grows by a tenth of the window only.
  LagMeter m;
  for (int i = 0; i <= 20000; ++i) m.add(0.0001 * i, 0.00001 * i);
  EXPECT_NEAR(m.max_rise_s(), 0.1 * W, 2e-5);
  EXPECT_NEAR(m.max_lag_s(), 0.2, 1e-9);
}

TEST(LagMeter, CatchingUpIsNoRise) {
  LagMeter m;
  m.add(0.0, 0.050);
  m.add(0.3 * W, 0.020);
  m.add(0.6 * W, 0.000);
  EXPECT_DOUBLE_EQ(m.max_rise_s(), 0.0);
}

TEST(LagMeter, ObservationsOlderThanTheWindowAreForgotten) {
  LagMeter m;
  m.add(0.0, 0.0);
  m.add(3 * W, 0.040);  // no window holds both
  EXPECT_DOUBLE_EQ(m.max_rise_s(), 0.0);
  m.add(3.5 * W, 0.045);
  EXPECT_NEAR(m.max_rise_s(), 0.005, 1e-12);
}

}  // namespace
}  // namespace gyro::rig
