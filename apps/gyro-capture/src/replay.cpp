#include "replay.h"

#include <algorithm>

namespace gyro::capture {

std::size_t run_replay(Session& session, std::span<const std::uint8_t> stream,
                       const std::function<void(std::span<const std::uint8_t>)>& received) {
  Time now{0};
  std::size_t pos = 0;
  session.start(now);
  while (session.phase() != Phase::finished) {
    if (session.awaiting_bytes()) {
      if (pos >= stream.size()) {
        session.on_end_of_stream(now);  // stops, or leaves replies to take (window closed)
        continue;
      }
      const auto byte = stream.subspan(pos, 1);
      ++pos;
      if (received) received(byte);
      session.on_bytes(byte, now);
      continue;
    }
    if (session.phase() == Phase::prompting) {
      session.confirm(now);
      continue;
    }
    const auto deadline = session.next_deadline();
    if (!deadline) break;
    now = std::max(now, *deadline);
    session.on_timer(now);
  }
  return pos;
}

}  // namespace gyro::capture
