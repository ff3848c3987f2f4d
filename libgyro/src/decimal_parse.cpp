// The log readers' number parsing (decimal_parse.h). The reader finds the
// lines in blocks read with read(2); numbers of the common `-?digits.digits`
// form (at most 19 digits) are converted exactly by hand (Clinger's exact
// case: a mantissa <= 2^53 divided by a power of ten <= 1e22, one correctly
// rounded IEEE division); anything else goes to fast_float, which is exact
// too. bench/ measures it.
#include "decimal_parse.h"

#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <system_error>

namespace gyro::detail {

std::optional<double> parse_number_field(std::string_view text) noexcept {
  const char* const b = text.data();
  const char* const e = b + text.size();
  double v = 0.0;
  if (const char* q = parse_simple_decimal(b, e, v); q == e && q != nullptr) return v;
  if (text.empty() || text.front() == '+') return std::nullopt;
  const auto r = fast_float::from_chars(b, e, v);
  if (r.ec != std::errc{} || r.ptr != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> parse_uint_field(std::string_view text) noexcept {
  if (text.empty() || !is_digit(text.front())) return std::nullopt;
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc{} || r.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace gyro::detail
