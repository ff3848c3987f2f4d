// gyro-capture's stderr lines (see stderr_line.h).
#include "stderr_line.h"

#include <cstdio>

#include "gyro/text_escape.h"

namespace gyro::capture {

void stderr_line(std::string_view text) {
  std::fprintf(stderr, "gyro-capture: %s\n", escape_control(text).c_str());
  std::fflush(stderr);
}

}  // namespace gyro::capture
