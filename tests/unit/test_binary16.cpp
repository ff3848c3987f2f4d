// Tests of gyro/binary16.h (host, exact) and of wire.h's binary32 helpers
// (the firmware's), against an independent formula and against each other.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "gyro/binary16.h"
#include "gyro/wire.h"

namespace {

// The value of a binary16 pattern from its fields with ldexp: the definition
// in IEEE 754, written independently of the library's bit manipulation.
double reference_value(std::uint16_t h) {
  const int sign = (h >> 15) & 1;
  const int exp = (h >> 10) & 0x1F;
  const int frac = h & 0x3FF;
  double v = 0.0;
  if (exp == 0x1F) {
    v = frac == 0 ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  } else if (exp == 0) {
    v = std::ldexp(static_cast<double>(frac), -24);
  } else {
    v = std::ldexp(static_cast<double>(1024 + frac), exp - 25);
  }
  return sign ? -v : v;
}

bool is_nan_pattern(std::uint16_t h) { return (h & 0x7C00u) == 0x7C00u && (h & 0x3FFu) != 0; }

std::uint64_t bits_of(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(Binary16, EveryPatternDecodesToTheFieldFormula) {
  for (std::uint32_t i = 0; i < 65536; ++i) {
    const auto h = static_cast<std::uint16_t>(i);
    const double got = gyro::binary16_to_double(h);
    const double want = reference_value(h);
    if (is_nan_pattern(h)) {
      ASSERT_TRUE(std::isnan(got)) << "pattern 0x" << std::hex << i;
      ASSERT_EQ(std::signbit(got), (h & 0x8000u) != 0) << "pattern 0x" << std::hex << i;
      // Quiet: the top fraction bit of the double is set.
      ASSERT_NE(bits_of(got) & (std::uint64_t{1} << 51), 0u) << "pattern 0x" << std::hex << i;
    } else {
      // Bit equality also checks the sign of zero.
      ASSERT_EQ(bits_of(got), bits_of(want))
          << "pattern 0x" << std::hex << i << " got " << got << " want " << want;
    }
  }
}

TEST(Binary16, EveryPatternRoundTripsThroughEncode) {
  for (std::uint32_t i = 0; i < 65536; ++i) {
    const auto h = static_cast<std::uint16_t>(i);
    const std::uint16_t back = gyro::binary16_from_double(gyro::binary16_to_double(h));
    if (is_nan_pattern(h)) {
      // NaN comes back as the quiet NaN of the same sign.
      ASSERT_EQ(back, (h & 0x8000u) | 0x7E00u) << std::hex << i;
    } else {
      ASSERT_EQ(back, h) << "pattern 0x" << std::hex << i;
    }
  }
}

TEST(Binary16, SpecialValues) {
  EXPECT_EQ(gyro::binary16_from_double(0.0), 0x0000u);
  EXPECT_EQ(gyro::binary16_from_double(-0.0), 0x8000u);
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::infinity()), 0x7C00u);
  EXPECT_EQ(gyro::binary16_from_double(-std::numeric_limits<double>::infinity()), 0xFC00u);
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::quiet_NaN()), 0x7E00u);
  EXPECT_EQ(gyro::binary16_from_double(-std::numeric_limits<double>::quiet_NaN()), 0xFE00u);
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::signaling_NaN()), 0x7E00u);
  EXPECT_EQ(gyro::binary16_from_double(1.0), 0x3C00u);
  EXPECT_EQ(gyro::binary16_from_double(-2.0), 0xC000u);
  EXPECT_EQ(gyro::binary16_from_double(0.5), 0x3800u);
  EXPECT_EQ(gyro::binary16_to_double(0x3555u), 0.333251953125);
  EXPECT_EQ(gyro::binary16_to_double(0x7BFFu), gyro::kBinary16Max);
  EXPECT_EQ(gyro::binary16_to_double(0x0001u), gyro::kBinary16MinSubnormal);
  EXPECT_EQ(gyro::binary16_to_double(0x0400u), gyro::kBinary16MinNormal);
  EXPECT_EQ(gyro::kBinary16MinSubnormal, std::ldexp(1.0, -24));
  EXPECT_EQ(gyro::kBinary16MinNormal, std::ldexp(1.0, -14));
  // Double subnormals and the smallest double go to signed zero.
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::denorm_min()), 0x0000u);
  EXPECT_EQ(gyro::binary16_from_double(-std::numeric_limits<double>::min()), 0x8000u);
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::max()), 0x7C00u);
  EXPECT_EQ(gyro::binary16_from_double(-std::numeric_limits<double>::max()), 0xFC00u);
}

TEST(Binary16, OverflowBoundary) {
  EXPECT_EQ(gyro::binary16_from_double(65504.0), 0x7BFFu);
  EXPECT_EQ(gyro::binary16_from_double(65519.99), 0x7BFFu);
  EXPECT_EQ(gyro::binary16_from_double(std::nextafter(65520.0, 0.0)), 0x7BFFu);
  EXPECT_EQ(gyro::binary16_from_double(65520.0), 0x7C00u);  // the tie goes to the even: inf
  EXPECT_EQ(gyro::binary16_from_double(-65520.0), 0xFC00u);
  EXPECT_EQ(gyro::binary16_from_double(-65519.99), 0xFBFFu);
  EXPECT_EQ(gyro::binary16_from_double(65536.0), 0x7C00u);
  EXPECT_EQ(gyro::binary16_from_double(1e300), 0x7C00u);
}

TEST(Binary16, SubnormalBoundary) {
  const double tiny = std::ldexp(1.0, -24);
  EXPECT_EQ(gyro::binary16_from_double(tiny), 0x0001u);
  EXPECT_EQ(gyro::binary16_from_double(tiny / 2), 0x0000u);  // tie to the even 0
  EXPECT_EQ(gyro::binary16_from_double(-tiny / 2), 0x8000u);
  EXPECT_EQ(gyro::binary16_from_double(std::nextafter(tiny / 2, 1.0)), 0x0001u);
  EXPECT_EQ(gyro::binary16_from_double(-std::nextafter(tiny / 2, 1.0)), 0x8001u);
  EXPECT_EQ(gyro::binary16_from_double(std::nextafter(tiny / 2, 0.0)), 0x0000u);
  EXPECT_EQ(gyro::binary16_from_double(1.5 * tiny), 0x0002u);  // tie: 1 is odd, 2 even
  EXPECT_EQ(gyro::binary16_from_double(2.5 * tiny), 0x0002u);  // tie: 2 even
  EXPECT_EQ(gyro::binary16_from_double(std::nextafter(2.5 * tiny, 1.0)), 0x0003u);
  // The largest subnormal rounding up into the smallest normal.
  const double top = std::ldexp(1023.5, -24);
  EXPECT_EQ(gyro::binary16_from_double(top), 0x0400u);
  EXPECT_EQ(gyro::binary16_from_double(std::nextafter(top, 0.0)), 0x03FFu);
}

TEST(Binary16, HalfwayCasesTieToEvenEverywhere) {
  // Between every pair of adjacent finite positive patterns h, h+1 the
  // midpoint (exact in double) goes to the even one; a double step either
  // side goes to the nearer one.
  for (std::uint32_t i = 0; i < 0x7BFFu; ++i) {
    const auto h = static_cast<std::uint16_t>(i);
    const double a = reference_value(h);
    const double b = reference_value(static_cast<std::uint16_t>(h + 1));
    const double mid = (a + b) / 2;  // exact: a and b have at most 11 significant bits
    const auto even = static_cast<std::uint16_t>((h & 1u) ? h + 1 : h);
    ASSERT_EQ(gyro::binary16_from_double(mid), even) << std::hex << i;
    ASSERT_EQ(gyro::binary16_from_double(std::nextafter(mid, 0.0)), h) << std::hex << i;
    ASSERT_EQ(gyro::binary16_from_double(std::nextafter(mid, 1e9)), h + 1) << std::hex << i;
    ASSERT_EQ(gyro::binary16_from_double(-mid), even | 0x8000u) << std::hex << i;
  }
}

TEST(Binary16, RoundsToNearestForRandomDoubles) {
  // Property check against a brute force neighbour search.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> mag(-30.0, 17.0);
  for (int k = 0; k < 200000; ++k) {
    const double x = std::ldexp(std::uniform_real_distribution<double>(1.0, 2.0)(rng),
                                static_cast<int>(std::floor(mag(rng))));
    const std::uint16_t h = gyro::binary16_from_double(x);
    if (x >= 65520.0) {
      ASSERT_EQ(h, 0x7C00u) << x;
      continue;
    }
    ASSERT_LT(h, 0x7C00u) << x;
    const double v = reference_value(h);
    const double err = std::fabs(v - x);
    if (h > 0) {
      ASSERT_LE(err, std::fabs(reference_value(static_cast<std::uint16_t>(h - 1)) - x)) << x;
    }
    if (h < 0x7BFF) {
      ASSERT_LE(err, std::fabs(reference_value(static_cast<std::uint16_t>(h + 1)) - x)) << x;
    }
  }
}

// --- wire.h's binary32 helpers (the firmware's) agree with the double ones ----

TEST(Binary16, WireDecodeAgreesForEveryPattern) {
  for (std::uint32_t i = 0; i < 65536; ++i) {
    const auto h = static_cast<std::uint16_t>(i);
    const float f = gyro::wire::float_from_binary16(h);
    const double d = gyro::binary16_to_double(h);
    if (is_nan_pattern(h)) {
      ASSERT_TRUE(std::isnan(f)) << std::hex << i;
      ASSERT_EQ(std::signbit(f), std::signbit(d)) << std::hex << i;
    } else {
      ASSERT_EQ(bits_of(static_cast<double>(f)), bits_of(d)) << std::hex << i;
    }
  }
}

TEST(Binary16, WireEncodeAgreesForEveryPatternAndItsNeighbours) {
  // Every binary16 value, the float midpoints between neighbours and one
  // float step either side of them: the rounding-sensitive inputs.
  for (std::uint32_t i = 0; i < 65536; ++i) {
    const auto h = static_cast<std::uint16_t>(i);
    const float f = gyro::wire::float_from_binary16(h);
    ASSERT_EQ(gyro::wire::binary16_from_float(f), gyro::binary16_from_double(static_cast<double>(f)))
        << std::hex << i;
    if (!is_nan_pattern(h)) {
      ASSERT_EQ(gyro::wire::binary16_from_float(f), h) << std::hex << i;
    }
    if ((h & 0x7FFFu) < 0x7C00u) {
      const float next = gyro::wire::float_from_binary16(static_cast<std::uint16_t>(h + 1));
      const float mid = (f + next) / 2;  // exact in float: 11-bit values
      for (float x : {mid, std::nextafter(mid, 0.0f), std::nextafter(mid, 1e30f * (f < 0 ? -1 : 1))}) {
        ASSERT_EQ(gyro::wire::binary16_from_float(x), gyro::binary16_from_double(static_cast<double>(x)))
            << std::hex << i << " x=" << x;
      }
    }
  }
}

TEST(Binary16, WireEncodeAgreesForRandomFloats) {
  std::mt19937 rng(42);
  for (int k = 0; k < 2000000; ++k) {
    const auto bits = static_cast<std::uint32_t>(rng());
    const float f = std::bit_cast<float>(bits);
    const std::uint16_t a = gyro::wire::binary16_from_float(f);
    const std::uint16_t b = gyro::binary16_from_double(static_cast<double>(f));
    ASSERT_EQ(a, b) << std::hex << bits << " f=" << f;  // NaNs included: both give sign | 0x7E00
    if (std::isnan(f)) {
      ASSERT_EQ(a, ((bits >> 16) & 0x8000u) | 0x7E00u) << std::hex << bits;
    }
  }
  // And floats in the range a yaw takes, densely.
  std::uniform_real_distribution<float> yaw(-400.0f, 400.0f);
  for (int k = 0; k < 1000000; ++k) {
    const float f = yaw(rng);
    ASSERT_EQ(gyro::wire::binary16_from_float(f), gyro::binary16_from_double(static_cast<double>(f))) << f;
  }
}

TEST(Binary16, WireQuietNaNConstantIsAQuietNaN) {
  EXPECT_TRUE(std::isnan(gyro::binary16_to_double(gyro::wire::kBinary16QuietNaN)));
  EXPECT_EQ(gyro::binary16_from_double(std::numeric_limits<double>::quiet_NaN()),
            gyro::wire::kBinary16QuietNaN);
}

}  // namespace
