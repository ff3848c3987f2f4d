// gyro-rig --rotate (see rotation_option.h).
#include "rotation_option.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <string>

#include "gyro/text_escape.h"

namespace gyro::rig {

Result<RotationSegment> parse_rotation(std::string_view text) {
  double a = 0, b = 0, r = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in{std::string(text)};
  in >> a >> c1 >> b >> c2 >> r;
  bool ok = in && c1 == ':' && c2 == ':' && std::isfinite(a) && std::isfinite(b) && std::isfinite(r) &&
            b > a && a >= 0;
  if (ok) {
    in >> std::ws;
    ok = in.eof();
  }
  if (!ok) {
    return make_error(Errc::invalid_argument,
                      fmt::format("--rotate {}: expected START:END:RATE with 0 <= START < END (simulated "
                                  "seconds, deg/s about Z)",
                                  quoted_excerpt(text)));
  }
  RotationSegment seg;
  seg.start_s = a;
  seg.end_s = b;
  seg.rate_dps = {0.0, 0.0, r};
  return seg;
}

}  // namespace gyro::rig
