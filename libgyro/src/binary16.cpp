// binary16 <-> double, on bit patterns (see gyro/binary16.h).
#include "gyro/binary16.h"

#include <bit>
#include <cstdint>

namespace gyro {

namespace {
constexpr std::uint64_t kDoubleSignBit = 0x8000000000000000ull;
constexpr std::uint64_t kDoubleFracMask = (std::uint64_t{1} << 52) - 1u;
}  // namespace

double binary16_to_double(std::uint16_t h) noexcept {
  const std::uint64_t sign = (h & 0x8000u) ? kDoubleSignBit : 0u;
  const std::uint32_t exp = (h >> 10) & 0x1Fu;
  std::uint64_t frac = h & 0x3FFu;
  std::uint64_t bits = 0;
  if (exp == 0x1Fu) {
    // inf, or NaN: keep the payload in the top fraction bits, force quiet.
    bits = sign | 0x7FF0000000000000ull | (frac << 42);
    if (frac != 0) bits |= std::uint64_t{1} << 51;
  } else if (exp != 0) {
    // Normal: rebias 15 -> 1023.
    bits = sign | (static_cast<std::uint64_t>(exp + 1008u) << 52) | (frac << 42);
  } else if (frac == 0) {
    bits = sign;  // +-0
  } else {
    // Subnormal frac * 2^-24: normalise so that bit 10 is the implicit one.
    std::uint32_t e = 1023u - 14u;  // exponent of 2^-14 before shifting
    while ((frac & 0x400u) == 0) {
      frac <<= 1;
      --e;
    }
    bits = sign | (static_cast<std::uint64_t>(e) << 52) | ((frac & 0x3FFu) << 42);
  }
  return std::bit_cast<double>(bits);
}

// Rounds straight from the double's 53-bit significand, never through
// float, which would round twice.
std::uint16_t binary16_from_double(double x) noexcept {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const auto sign = static_cast<std::uint16_t>((bits >> 48) & 0x8000u);
  const auto exp = static_cast<std::int32_t>((bits >> 52) & 0x7FFu);
  std::uint64_t frac = bits & kDoubleFracMask;
  if (exp == 0x7FF) {
    if (frac == 0) return static_cast<std::uint16_t>(sign | 0x7C00u);  // +-inf
    return static_cast<std::uint16_t>(sign | 0x7E00u);                 // the quiet NaN, as wire.h does
  }
  const std::int32_t e = exp - 1023;  // unbiased; double subnormals are far below 2^-25
  if (e > 15) return static_cast<std::uint16_t>(sign | 0x7C00u);
  if (e >= -14) {
    // Normal range: keep 10 fraction bits, round the 42 dropped ones. A carry
    // out of the fraction bumps the exponent, and at e = 15 gives inf: both right.
    std::uint64_t half = (static_cast<std::uint64_t>(e + 15) << 10) | (frac >> 42);
    const std::uint64_t rest = frac & ((std::uint64_t{1} << 42) - 1u);
    const std::uint64_t halfway = std::uint64_t{1} << 41;
    if (rest > halfway || (rest == halfway && (half & 1u))) ++half;
    return static_cast<std::uint16_t>(sign | half);
  }
  if (e < -25) return sign;  // below half the smallest subnormal: +-0
  // Subnormal: value = sig * 2^(e-52) with the 53-bit significand sig; in
  // units of 2^-24 that is sig >> (28 - e), 43..53 dropped bits.
  const std::uint64_t sig = frac | (std::uint64_t{1} << 52);
  const auto shift = static_cast<std::uint32_t>(28 - e);
  std::uint64_t half = sig >> shift;
  const std::uint64_t rest = sig & ((std::uint64_t{1} << shift) - 1u);
  const std::uint64_t halfway = std::uint64_t{1} << (shift - 1u);
  if (rest > halfway || (rest == halfway && (half & 1u))) ++half;  // may become the smallest normal
  return static_cast<std::uint16_t>(sign | half);
}

}  // namespace gyro
