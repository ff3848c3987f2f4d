// The stream writers' rule for extra metadata (metadata_check.h).
#include "metadata_check.h"

#include <fmt/format.h>

#include <algorithm>

namespace gyro::detail {

Result<void> check_extra_metadata(const std::vector<std::pair<std::string, std::string>>& extra,
                                  std::span<const std::string_view> writer_keys) {
  const auto invalid = [](std::string message) {
    return make_error(Errc::invalid_argument, std::move(message));
  };
  const auto has_line_end = [](const std::string& x) { return x.find_first_of("\r\n") != std::string::npos; };
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const auto& [key, value] = extra[i];
    if (key.empty() || key.find(':') != std::string::npos || has_line_end(key) ||
        std::find(writer_keys.begin(), writer_keys.end(), key) != writer_keys.end())
      return invalid(fmt::format(
          "metadata key '{}' is not allowed (empty, ':', a line end, or a key the writer sets)", key));
    if (has_line_end(value)) return invalid(fmt::format("metadata value of '{}' has a line end", key));
    for (std::size_t j = 0; j < i; ++j)
      if (extra[j].first == key) return invalid(fmt::format("metadata key '{}' given twice", key));
  }
  return {};
}

}  // namespace gyro::detail
