// gyro/binary16.h: IEEE 754 half precision (binary16) <-> double, exactly.
//
// The paper's device sends its yaw as a binary16 (1 sign bit, 5 exponent bits
// with bias 15, 10 fraction bits): the host turns those 16 bits into a double
// and, for tests and the virtual rig, a double into 16 bits.
//
//   * binary16_to_double is exact for all 65536 patterns: +-0, the
//     subnormals (multiples of 2^-24), the normals up to 65504, +-inf, and NaN
//     (a quiet NaN of the same sign; the payload is kept in the top fraction
//     bits of the double).
//   * binary16_from_double rounds to nearest, ties to even, straight from the
//     double's 53-bit significand (never through float, which would round
//     twice), and does what IEEE 754 does at the ends: |x| >= 65520 (half-way
//     between 65504 and the next step, 65536) gives +-inf, |x| <= 2^-25 gives
//     +-0 (2^-25 itself is a tie and goes to the even 0), anything in between
//     is the nearest subnormal or normal. The sign of zero is kept. Every NaN
//     gives the quiet NaN 0x7E00 with the sign kept (as wire.h's float version).
//
// Neither function can fail. The firmware's float versions (on binary32 bit
// patterns, freestanding) are in gyro/wire.h; for every float f,
// wire::binary16_from_float(f) == binary16_from_double(double(f)), because
// float -> double is exact (the tests check it).
#pragma once

#include <cstdint>

namespace gyro {

/// The binary16 bit pattern `h` as a double, exactly (every pattern is a
/// double). NaN patterns give a quiet NaN of the same sign. Never fails.
double binary16_to_double(std::uint16_t h) noexcept;

/// The binary16 pattern nearest to `x` (ties to even). |x| >= 65520 gives
/// +-inf (0x7C00 / 0xFC00), tiny values +-0 or a subnormal, NaN the quiet
/// NaN 0x7E00 with the sign of `x` (payload dropped). Never fails.
std::uint16_t binary16_from_double(double x) noexcept;

/// Largest finite binary16 value (pattern 0x7BFF).
inline constexpr double kBinary16Max = 65504.0;
/// Smallest positive subnormal binary16 value, 2^-24 (pattern 0x0001).
inline constexpr double kBinary16MinSubnormal = 5.9604644775390625e-08;
/// Smallest positive normal binary16 value, 2^-14 (pattern 0x0400).
inline constexpr double kBinary16MinNormal = 6.103515625e-05;

}  // namespace gyro
