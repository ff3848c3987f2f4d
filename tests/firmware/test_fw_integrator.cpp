// Tests of fw_integrator.h: the fixed-point form of the paper's equations
// (2)-(4) against long double references, the micros() wrap, the extremes
// of N and of the raw data, saturation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "fw_integrator.h"
#include "gyro/sensor_model.h"

namespace gyro::fw {
namespace {

constexpr long double kLsbPerDps = 131.0L;

// Reference yaw in degrees, long double: sum of (raw - bias) / 131 * dt.
struct Reference {
  long double bias_lsb = 0;
  long double yaw_deg = 0;
  void step(std::int16_t raw, std::uint32_t dt_us) {
    yaw_deg += (static_cast<long double>(raw) - bias_lsb) / kLsbPerDps * static_cast<long double>(dt_us) / 1e6L;
  }
};

TEST(FwIntegrator, StartsAtZero) {
  Integrator in;
  in.reset(1470, 10, 12345, 0);
  EXPECT_EQ(in.accumulator(), 0);
  EXPECT_EQ(in.yaw_udeg(), 0);
  EXPECT_EQ(in.last_us(), 12345u);
  EXPECT_FALSE(in.saturated());
}

TEST(FwIntegrator, AccumulatorIsExactOnKnownSteps) {
  // Bias 10/3 LSB (N = 3): not representable in binary, exact here.
  Integrator in;
  in.reset(10, 3, 1000, 0);
  in.step(135, 1001000);   // dt 1e6 us: (405 - 10) * 1e6
  in.step(-20, 1501000);   // dt 5e5 us: (-60 - 10) * 5e5
  const std::int64_t expected = 395LL * 1000000 - 70LL * 500000;
  EXPECT_EQ(in.accumulator(), expected);
  // yaw = 360e6 / (3 * 131) udeg = 916030.53.. -> 916031 (rounded to nearest).
  EXPECT_EQ(in.yaw_udeg(), 916031);
  EXPECT_NEAR(in.yaw_deg(), 0.91603053f, 1e-6f);
  EXPECT_EQ(in.steps(), 2u);
  EXPECT_EQ(in.last_us(), 1501000u);
}

TEST(FwIntegrator, NegativeYawRoundsSymmetrically) {
  Integrator in;
  in.reset(10, 3, 0, 0);
  in.step(-135, 1000000);  // (-405 - 10) * 1e6 -> -415e6 / 393 = -1055979.64
  EXPECT_EQ(in.yaw_udeg(), -1055980);
}

TEST(FwIntegrator, OtherFullScalesUseTheirSensitivity) {
  Integrator in;
  in.reset(0, 1, 0, 3);  // 16.4 LSB per deg/s
  in.step(164, 1000000);  // 10 deg/s for 1 s
  EXPECT_EQ(in.yaw_udeg(), 10000000);
}

TEST(FwIntegrator, DtIsCorrectAcrossTheMicrosWrap) {
  Integrator in;
  const std::uint32_t t0 = 0xFFFFFF00u;  // 256 us before the wrap
  in.reset(0, 1, t0, 0);
  in.step(131, 0x00000100u);  // 512 us later, after the wrap
  EXPECT_EQ(in.accumulator(), 131LL * 512);
  EXPECT_EQ(in.last_us(), 0x100u);
  EXPECT_FALSE(in.saturated());
}

TEST(FwIntegrator, HourAt1kHzMatchesLongDoubleWithin1e6Deg) {
  // One hour of 1 kHz samples with loop jitter, starting 30 minutes before
  // the micros() wrap, the bias from N = 10 noisy samples.
  gyro::Rng rng(2023);
  auto noisy = [&rng] { return static_cast<std::int16_t>(std::lround(147.0 + 7.0 * rng.normal())); };
  std::int32_t bias_sum = 0;
  const std::uint16_t n = 10;
  for (int i = 0; i < n; ++i) bias_sum += noisy();
  std::uint32_t t = 0xFFFFFFFFu - 1800000000u;
  Integrator in;
  in.reset(bias_sum, n, t, 0);
  Reference ref;
  ref.bias_lsb = static_cast<long double>(bias_sum) / n;
  std::uint64_t elapsed_us = 0;
  bool wrapped = false;
  while (elapsed_us < 3600ull * 1000000ull) {
    const auto dt = static_cast<std::uint32_t>(980 + rng.next_u64() % 41);  // 980..1020 us
    const std::uint32_t before = t;
    t += dt;
    wrapped = wrapped || t < before;
    elapsed_us += dt;
    const std::int16_t raw = noisy();
    in.step(raw, t);
    ref.step(raw, dt);
  }
  ASSERT_TRUE(wrapped) << "the hour must cross the micros() wrap";
  const long double got_deg = static_cast<long double>(in.yaw_udeg()) * 1e-6L;
  EXPECT_LE(std::fabs(got_deg - ref.yaw_deg), 1e-6L) << "reference " << static_cast<double>(ref.yaw_deg);
  EXPECT_FALSE(in.saturated());
  // The accumulator itself is N * the reference in LSB * us.
  const long double acc_ref = ref.yaw_deg * kLsbPerDps * 1e6L * n;
  EXPECT_LE(std::fabs(static_cast<long double>(in.accumulator()) - acc_ref), 1e-9L * std::fabs(acc_ref) + 1.0L);
}

TEST(FwIntegrator, OneSampleBias) {
  Integrator in;
  in.reset(-32768, 1, 0, 0);
  in.step(32767, 1000);  // calib = 65535 LSB for 1 ms
  EXPECT_EQ(in.accumulator(), 65535LL * 1000);
  EXPECT_EQ(in.yaw_udeg(), static_cast<std::int32_t>(std::llround(65535.0L * 1000 / 131)));
}

TEST(FwIntegrator, MaximumNAtTheExtremesDoesNotOverflow) {
  // raw * N - bias_sum = 32767 * 65535 + 32768 * 65535 = 65535^2 > 2^31.
  Integrator in;
  in.reset(-32768 * 65535, 65535, 0, 0);
  in.step(32767, 1000000);  // 1 s at +500 deg/s relative to the bias
  const std::int64_t calib = 65535LL * 65535LL;
  EXPECT_EQ(in.accumulator(), calib * 1000000LL);
  // yaw = 65535 LSB / 131 * 1 s = 500.2671755.. deg.
  EXPECT_EQ(in.yaw_udeg(), static_cast<std::int32_t>(std::llround(65535.0L * 1e6L / 131)));
  EXPECT_FALSE(in.saturated());
  // And the other way round.
  Integrator neg;
  neg.reset(32767 * 65535, 65535, 0, 0);
  neg.step(-32768, 1000000);
  EXPECT_EQ(neg.accumulator(), -calib * 1000000LL);
}

TEST(FwIntegrator, YawBeyondTheInt32MicrodegreeRangeSaturates) {
  Integrator in;
  in.reset(0, 1, 0, 0);
  // 250 deg/s for 9 s = 2250 deg > 2147.48 deg.
  for (std::uint32_t s = 1; s <= 9; ++s) in.step(32750, s * 1000000u);
  EXPECT_EQ(in.yaw_udeg(), std::numeric_limits<std::int32_t>::max());
  EXPECT_TRUE(in.saturated());
  EXPECT_NEAR(in.yaw_deg(), 32750.0f / 131.0f * 9.0f, 0.01f) << "the float yaw does not saturate";
  in.zero();
  EXPECT_EQ(in.yaw_udeg(), 0);
  EXPECT_FALSE(in.saturated());
}

TEST(FwIntegrator, AStalledLoopIsClampedAndFlagged) {
  Integrator in;
  in.reset(0, 1, 0, 0);
  in.step(1, 0xF0000000u);  // a 67-minute step
  EXPECT_EQ(in.accumulator(), static_cast<std::int64_t>(Integrator::kMaxStepUs));
  EXPECT_TRUE(in.saturated());
}

TEST(FwIntegrator, AccumulatorIsHeldAtItsLimit) {
  Integrator in;
  in.reset(-32768 * 65535, 65535, 0, 0);
  std::uint32_t t = 0;
  for (int i = 0; i < 10; ++i) {
    t += Integrator::kMaxStepUs;  // each step adds 65535^2 * 2^30 ~ 2^62
    in.step(32767, t);
  }
  EXPECT_EQ(in.accumulator(), Integrator::kAccLimit);
  EXPECT_TRUE(in.saturated());
  EXPECT_EQ(in.yaw_udeg(), std::numeric_limits<std::int32_t>::max());
}

TEST(FwIntegrator, ZeroKeepsBiasAndTime) {
  Integrator in;
  in.reset(1310, 10, 0, 0);  // bias 131 LSB = 1 deg/s
  in.step(262, 1000000);
  EXPECT_EQ(in.yaw_udeg(), 1000000);
  in.zero();
  EXPECT_EQ(in.yaw_udeg(), 0);
  in.step(262, 1500000);  // 0.5 s more at 1 deg/s relative to the bias
  EXPECT_EQ(in.yaw_udeg(), 500000);
  EXPECT_EQ(in.bias_sum(), 1310);
  EXPECT_EQ(in.samples(), 10);
}

}  // namespace
}  // namespace gyro::fw
