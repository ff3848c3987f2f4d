// replay.h: drives a Session from a recorded byte stream instead of a port.
//
// `gyro-capture --replay FILE` runs the same campaign (the same options)
// over the bytes of FILE, as if the device had sent them: whenever the
// session waits for device bytes, the next recorded byte is delivered;
// otherwise the virtual clock jumps to the session's next deadline. So the
// request times are exactly the poll schedule (t_s = k * interval), no
// timeout ever fires (a recorded stream has no gaps to measure), and the
// run ends early at the end of the file (the campaign then stops, and the
// run cut short keeps its .partial). A prompt (--paper-firmware) is
// confirmed at once: the recording already holds the device's answers.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "session.h"

namespace gyro::capture {

/// Runs `session` (not started yet) over `stream` until it finishes or the
/// stream ends; `received` (may be empty) sees every byte delivered, in
/// order (for --raw-out). Returns the number of bytes delivered.
std::size_t run_replay(Session& session, std::span<const std::uint8_t> stream,
                       const std::function<void(std::span<const std::uint8_t>)>& received = {});

/// Why a replay gave no reading, when the stream says: a recording that
/// holds paper frames and no frame of our firmware, replayed without
/// `paper_firmware`, was made from the paper's firmware (which never
/// answers identify). A sentence naming --paper-firmware, or nullopt (a
/// reading was taken, --paper-firmware was given, or the stream has frames
/// of our firmware or none at all).
std::optional<std::string> replay_hint(std::span<const std::uint8_t> stream, const SessionConfig& config,
                                       const SessionStats& stats);

}  // namespace gyro::capture
