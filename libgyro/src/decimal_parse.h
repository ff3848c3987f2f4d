// decimal_parse.h (internal): the log readers' number parsing. The hand fast
// path converts the common `-?digits.digits` form exactly (Clinger's exact
// case); anything else goes to fast_float, which is exact too.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

namespace gyro::detail {

inline constexpr std::array<double, 23> kPow10 = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
// The row parsers call the number parser three times a row: it must be
// inlined there (grown by the 6-digit step, GCC stopped doing so).
#if defined(__GNUC__)
#define GYRO_DECIMAL_INLINE [[gnu::always_inline]] inline
#else
#define GYRO_DECIMAL_INLINE inline
#endif

inline constexpr std::uint64_t kTwoTo53 = std::uint64_t{1} << 53;

inline unsigned digit_value(char c) noexcept {
  return static_cast<unsigned>(static_cast<unsigned char>(c)) - '0';
}
inline bool is_digit(char c) noexcept { return digit_value(c) < 10u; }

/// Appends the run of digits at p (up to end) to m (which wraps after 19
/// digits: callers reject that by the count) and adds their count. (A SWAR
/// version, 8 digits a step, measured 20 % slower on these short runs.)
inline const char* read_digits(const char* p, const char* end, std::uint64_t& m,
                               std::size_t& count) noexcept {
  while (p != end && is_digit(*p)) {
    m = m * 10u + digit_value(*p);
    ++count;
    ++p;
  }
  return p;
}

/// The 6 bytes at p as a decimal number, when they are all digits (SWAR: the
/// bytes as one 64-bit word, as fast_float does 8 digits). Reads the 8
/// bytes at p: the caller makes sure they are there.
GYRO_DECIMAL_INLINE bool read_six_digits(const char* p, std::uint64_t& out) noexcept {
  std::uint64_t chunk = 0;
  std::memcpy(&chunk, p, sizeof chunk);
  if constexpr (std::endian::native != std::endian::little) return false;  // the scalar loop then
  // The 6 bytes with two '0' above them: 8 digits, or not.
  const std::uint64_t eight = (chunk & 0x0000FFFFFFFFFFFFull) | 0x3030000000000000ull;
  if (((eight & 0xF0F0F0F0F0F0F0F0ull) | (((eight + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) >> 4)) !=
      0x3333333333333333ull) {
    return false;
  }
  // Little endian: the first digit is the lowest byte; shifted up by two
  // bytes, the two zero digits lead.
  std::uint64_t v = (eight - 0x3030303030303030ull) << 16;
  v = ((v & 0x0F0F0F0F0F0F0F0Full) * 2561) >> 8;
  v = ((v & 0x00FF00FF00FF00FFull) * 6553601) >> 16;
  out = ((v & 0x0000FFFF0000FFFFull) * 42949672960001ull) >> 32;
  return true;
}

/// How many of the 8 bytes at p, from the first, are ASCII digits (8 when
/// all are): one test for a field whose length varies from row to row, where
/// a loop's exit would be mispredicted. Reads the 8 bytes at p: the caller
/// makes sure they are there.
GYRO_DECIMAL_INLINE unsigned leading_digits8(const char* p) noexcept {
  if constexpr (std::endian::native != std::endian::little) {
    unsigned k = 0;
    while (k < 8 && is_digit(p[k])) ++k;
    return k;
  }
  std::uint64_t w = 0;
  std::memcpy(&w, p, sizeof w);
  // Digits become 0..9; a byte sets its high bit when it is 10 or more (a
  // carry out of a byte only follows a non-digit, so the first one is exact).
  const std::uint64_t x = w ^ 0x3030303030303030ull;
  const std::uint64_t other = ((x + 0x7676767676767676ull) | x) & 0x8080808080808080ull;
  return other == 0 ? 8u : static_cast<unsigned>(std::countr_zero(other)) >> 3;
}

/// The index of the first byte equal to `c` among the 8 at p, or 8. Reads
/// the 8 bytes at p: the caller makes sure they are there.
GYRO_DECIMAL_INLINE unsigned find_byte8(const char* p, char c) noexcept {
  if constexpr (std::endian::native != std::endian::little) {
    unsigned k = 0;
    while (k < 8 && p[k] != c) ++k;
    return k;
  }
  std::uint64_t w = 0;
  std::memcpy(&w, p, sizeof w);
  const std::uint64_t x = w ^ (0x0101010101010101ull * static_cast<unsigned char>(c));
  // The zero bytes of x (a borrow marks bytes after the first zero only).
  const std::uint64_t zero = (x - 0x0101010101010101ull) & ~x & 0x8080808080808080ull;
  return zero == 0 ? 8u : static_cast<unsigned>(std::countr_zero(zero)) >> 3;
}

/// The hand fast path: `-?digits(.digits)?` with at most 19 digits and a
/// mantissa <= 2^53 (so m and 10^k are exact doubles and one division is
/// correctly rounded: Clinger's exact case). Returns the end of the number,
/// or nullptr when the text in [p, end) does not start with that form (the
/// caller then falls back).
GYRO_DECIMAL_INLINE const char* parse_simple_decimal(const char* p, const char* end, double& out) noexcept {
  // The sign without a branch: a rate's sign changes from row to row.
  const bool negative = p != end && *p == '-';
  p += negative ? 1 : 0;
  std::uint64_t m = 0;
  std::size_t int_digits = 0;
  p = read_digits(p, end, m, int_digits);
  if (int_digits == 0) return nullptr;
  std::size_t frac_digits = 0;
  if (p != end && *p == '.') {
    std::uint64_t six = 0;
    if (end - p > 8 && read_six_digits(p + 1, six) && !is_digit(p[7])) {
      // The writers' fixed 6 decimals: one step, not a digit at a time
      // (m * 10 + d is a chain of dependent multiplies).
      m = m * 1000000u + six;
      frac_digits = 6;
      p += 7;
    } else {
      p = read_digits(p + 1, end, m, frac_digits);
    }
    if (frac_digits == 0) return nullptr;
  }
  if (int_digits + frac_digits > 19 || m > kTwoTo53) return nullptr;
  const double v = static_cast<double>(m) / kPow10[frac_digits];
  out = negative ? -v : v;
  return p;
}

/// A whole field as a finite number (the form gyro/log.h's parse_log_number
/// documents), or nullopt.
std::optional<double> parse_number_field(std::string_view text) noexcept;

/// A whole field as an unsigned 64-bit integer (digits only), or nullopt.
std::optional<std::uint64_t> parse_uint_field(std::string_view text) noexcept;

}  // namespace gyro::detail
