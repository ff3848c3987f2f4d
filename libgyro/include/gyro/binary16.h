// gyro/binary16.h: IEEE 754 half precision (binary16) <-> double, exactly.
//
// The paper's device sends its yaw as a binary16 (1 sign bit, 5 exponent bits
// with bias 15, 10 fraction bits): the host turns those 16 bits into a double
// and, for tests and the virtual rig, a double into 16 bits. The firmware's
// float versions (freestanding, on binary32 bit patterns) are in gyro/wire.h.
//
//   double yaw = gyro::binary16_to_double(0x3400);      // 0.25
//   std::uint16_t h = gyro::binary16_from_double(-1.5);  // 0xBE00
#pragma once

#include <cstdint>

namespace gyro {

/// The binary16 bit pattern `h` as a double, exactly (every pattern is a
/// double: +-0, the subnormals (multiples of 2^-24), the normals up to
/// 65504, +-inf). NaN patterns give a quiet NaN of the same sign, the
/// payload kept in the top fraction bits. Never fails.
double binary16_to_double(std::uint16_t h) noexcept;

/// The binary16 pattern nearest to `x` (ties to even), as IEEE 754 does at
/// the ends: |x| >= 65520 (half-way between 65504 and the next step, 65536)
/// gives +-inf (0x7C00 / 0xFC00), |x| <= 2^-25 gives +-0 (2^-25 itself is a
/// tie and goes to the even 0), anything in between the nearest subnormal or
/// normal; the sign of zero is kept. NaN gives the quiet NaN 0x7E00 with the
/// sign of `x` (payload dropped), as wire.h's float version. For every float
/// f, wire::binary16_from_float(f) == binary16_from_double(double(f)) (float
/// -> double is exact). Never fails.
std::uint16_t binary16_from_double(double x) noexcept;

/// Largest finite binary16 value (pattern 0x7BFF).
inline constexpr double kBinary16Max = 65504.0;
/// Smallest positive subnormal binary16 value, 2^-24 (pattern 0x0001).
inline constexpr double kBinary16MinSubnormal = 5.9604644775390625e-08;
/// Smallest positive normal binary16 value, 2^-14 (pattern 0x0400).
inline constexpr double kBinary16MinNormal = 6.103515625e-05;

}  // namespace gyro
