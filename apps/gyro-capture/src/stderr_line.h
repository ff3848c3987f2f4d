// gyro-capture's one-line messages on stderr ("gyro-capture: ..."): the
// daemon's journal, a headless or replayed campaign, a stream. Escaped here,
// whatever the caller puts in: paths, port names and a device's or a file's
// words never reach a terminal raw.
//
//   stderr_line(fmt::format("wrote {}", path));
#pragma once

#include <string_view>

namespace gyro::capture {

/// Prints "gyro-capture: TEXT\n" on stderr, TEXT with its control
/// characters escaped (gyro/text_escape.h; escaping twice changes
/// nothing), and flushes.
void stderr_line(std::string_view text);

}  // namespace gyro::capture
