// Tests of fw_bias.h: the exact integer bias estimate and its spread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fw_bias.h"
#include "gyro/sensor_model.h"

namespace gyro::fw {
namespace {

// Sample standard deviation (n - 1) in long double, the reference.
long double reference_sd(const std::vector<std::int16_t>& xs) {
  long double mean = 0;
  for (auto x : xs) mean += x;
  mean /= static_cast<long double>(xs.size());
  long double ss = 0;
  for (auto x : xs) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<long double>(xs.size() - 1));
}

TEST(FwBias, SumIsExactOnKnownData) {
  BiasEstimator b;
  b.start(5);
  const std::int16_t xs[] = {140, 150, 145, 151, 146};  // sum 732
  bool done = false;
  for (auto x : xs) done = b.add(x);
  EXPECT_TRUE(done);
  EXPECT_TRUE(b.done());
  EXPECT_EQ(b.sum(), 732);
  EXPECT_EQ(b.count(), 5);
  // Deviations from 146.4: -6.4 3.6 -1.4 4.6 -0.4 -> ss 77.2, var 19.3,
  // sd 4.39317...
  EXPECT_EQ(b.spread_mlsb(), 4393u);
}

TEST(FwBias, DoneOnlyAtTheNthSampleAndExtraSamplesIgnored) {
  BiasEstimator b;
  b.start(3);
  EXPECT_FALSE(b.add(1));
  EXPECT_FALSE(b.add(2));
  EXPECT_FALSE(b.done());
  EXPECT_TRUE(b.add(3));
  EXPECT_FALSE(b.add(100));
  EXPECT_EQ(b.sum(), 6);
  EXPECT_EQ(b.count(), 3);
}

TEST(FwBias, NotStartedTakesNothing) {
  BiasEstimator b;
  EXPECT_FALSE(b.add(5));
  EXPECT_FALSE(b.done());
  EXPECT_EQ(b.sum(), 0);
}

TEST(FwBias, OneSampleHasNoSpread) {
  BiasEstimator b;
  b.start(1);
  EXPECT_TRUE(b.add(-32768));
  EXPECT_EQ(b.sum(), -32768);
  EXPECT_EQ(b.spread_mlsb(), 0u);
}

TEST(FwBias, ZeroSamplesIsTreatedAsOne) {
  BiasEstimator b;
  b.start(0);
  EXPECT_EQ(b.samples(), 1);
  EXPECT_TRUE(b.add(7));
}

TEST(FwBias, MaximumNAtTheInt16ExtremesDoesNotOverflow) {
  for (const std::int16_t x : {std::int16_t{-32768}, std::int16_t{32767}}) {
    BiasEstimator b;
    b.start(65535);
    for (int i = 0; i < 65535; ++i) b.add(x);
    EXPECT_TRUE(b.done());
    EXPECT_EQ(b.sum(), static_cast<std::int32_t>(x) * 65535);
    EXPECT_EQ(b.spread_mlsb(), 0u) << "constant data has no spread";
  }
}

TEST(FwBias, MaximumNAlternatingExtremesGivesTheReferenceSpread) {
  BiasEstimator b;
  b.start(65535);
  std::vector<std::int16_t> xs;
  for (int i = 0; i < 65535; ++i) xs.push_back(i % 2 ? std::int16_t{32767} : std::int16_t{-32768});
  for (auto x : xs) b.add(x);
  EXPECT_EQ(b.sum(), 32767 * 32767 + (-32768) * 32768);
  const long double sd = reference_sd(xs) * 1000;
  EXPECT_LE(std::fabs(static_cast<long double>(b.spread_mlsb()) - sd), 1.0L);
}

TEST(FwBias, SpreadMatchesLongDoubleOnNoisyData) {
  gyro::Rng rng(7);
  for (const int n : {2, 10, 1000, 65535}) {
    std::vector<std::int16_t> xs;
    for (int i = 0; i < n; ++i) xs.push_back(static_cast<std::int16_t>(std::lround(147 + 10 * rng.normal())));
    BiasEstimator b;
    b.start(static_cast<std::uint16_t>(n));
    std::int64_t sum = 0;
    for (auto x : xs) {
      b.add(x);
      sum += x;
    }
    EXPECT_EQ(b.sum(), sum) << "n=" << n;
    // floor(sqrt(floor(var*1e6))) is within 1 mLSB of the exact value.
    EXPECT_LE(std::fabs(static_cast<long double>(b.spread_mlsb()) - reference_sd(xs) * 1000), 1.0L) << "n=" << n;
  }
}

TEST(FwBias, IntegerSquareRoot) {
  EXPECT_EQ(isqrt64(0), 0u);
  EXPECT_EQ(isqrt64(1), 1u);
  EXPECT_EQ(isqrt64(3), 1u);
  EXPECT_EQ(isqrt64(4), 2u);
  EXPECT_EQ(isqrt64(1000000), 1000u);
  EXPECT_EQ(isqrt64(999999), 999u);
  EXPECT_EQ(isqrt64(0xFFFFFFFFFFFFFFFFull), 0xFFFFFFFFu);
  EXPECT_EQ(isqrt64(0xFFFFFFFE00000001ull), 0xFFFFFFFFu);  // (2^32-1)^2
  EXPECT_EQ(isqrt64(0xFFFFFFFE00000000ull), 0xFFFFFFFEu);
}

}  // namespace
}  // namespace gyro::fw
