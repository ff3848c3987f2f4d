// metadata_check.h (internal): the rule the stream writers (rate_log.cpp,
// imu_log.cpp) apply to the caller's extra `# key: value` lines, written
// once: a key is non-empty, has no ':' and no line end, is not one the
// writer sets itself and is given once; a value has no line end. (The run
// log's writer has a stricter rule of its own: no surrounding blanks.)
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyro/result.h"

namespace gyro::detail {

/// invalid_argument naming the first key or value that breaks the rule.
Result<void> check_extra_metadata(const std::vector<std::pair<std::string, std::string>>& extra,
                                  std::span<const std::string_view> writer_keys);

}  // namespace gyro::detail
