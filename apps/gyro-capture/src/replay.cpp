#include "replay.h"

#include <fmt/format.h>

#include <algorithm>

#include "gyro/frame_decoder.h"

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

std::optional<std::string> replay_hint(std::span<const std::uint8_t> stream, const SessionConfig& config,
                                       const SessionStats& stats) {
  if (config.paper_firmware || stats.readings > 0) return std::nullopt;
  FrameDecoder decoder;
  decoder.feed(stream, [](const DecodedFrame&) {});
  decoder.finish([](const DecodedFrame&) {});
  const FrameDecoderStats& s = decoder.stats();
  const std::uint64_t paper = s.count(FrameKind::paper);
  if (paper == 0 || s.frames_total() != paper) return std::nullopt;
  return fmt::format(
      "the stream holds {} paper frames and no frame of the gyro-drift firmware (no answer to identify): it was "
      "recorded from the paper's firmware; replay it with --paper-firmware",
      paper);
}

}  // namespace gyro::capture
