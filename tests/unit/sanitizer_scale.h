// sanitizer_scale.h: the size of a CPU-heavy unit test's random input, full
// in optimised builds and smaller under AddressSanitizer (-O0 and its checks
// make such a loop 5-10x slower; a bad read or write shows in the first
// thousands of iterations as well as in the millionth). The optimised (dev)
// run keeps the full size, so what the test proves there is unchanged.
//
//   for (std::size_t i = 0; i < gyro::testdata::sanitizer_scaled(1'000'000, 10); ++i) ...
#pragma once

#include <cstddef>

namespace gyro::testdata {

/// True in a build with AddressSanitizer (GCC's __SANITIZE_ADDRESS__,
/// clang's __has_feature(address_sanitizer)).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

/// `full`, or `full / divisor` under AddressSanitizer. The caller keeps
/// `full / divisor` large enough for every check of its test; divisor > 0.
constexpr std::size_t sanitizer_scaled(std::size_t full, std::size_t divisor) {
  return kAddressSanitizer ? full / divisor : full;
}

}  // namespace gyro::testdata
