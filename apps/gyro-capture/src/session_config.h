// session_config.h: what defines a capture campaign (SessionConfig) and the
// checks it must pass before a Session runs it.
//
//   SessionConfig config;
//   config.samples = {10, 50};
//   config.rounds = 3;
//   if (auto ok = validate(config); !ok) return fail(ok.error());
//   for (auto [n, round] : campaign_runs(config)) plan(n, round);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gyro/result.h"
#include "gyro/wire.h"
#include "schedule.h"

namespace gyro::capture {

/// Which reply frame the poll uses.
enum class FrameChoice {
  automatic,  ///< extended when the device answered identify, else paper
  paper,      ///< always the paper's 3-byte frame (request byte, header byte)
  extended,   ///< always the extended frame ('X'); needs our firmware
};

/// Everything that defines a campaign.
struct SessionConfig {
  std::vector<int> samples{10, 50, 100, 500, 1000};        ///< N of each condition, in order
  int rounds = 5;                                          ///< runs per N (>= 1)
  int first_round = 1;                                     ///< round number of the first run of each N
  int readings = 4000;                                     ///< readings per run (>= 1)
  Duration interval = std::chrono::milliseconds(15);       ///< poll period
  Duration reply_timeout = std::chrono::milliseconds(10);  ///< reply window after a request
  /// Silence after the last byte that confirms a pending paper frame.
  Duration quiet_gap = std::chrono::milliseconds(2);
  Duration command_timeout = std::chrono::milliseconds(500);         ///< identify / ack wait
  std::uint16_t calibration_interval_us = wire::kDefaultIntervalUs;  ///< N samples this far apart
  std::uint8_t request_byte = wire::kRequestPaper;                   ///< the paper request byte
  std::uint8_t header_byte = wire::kHeaderPaper;                     ///< the paper reply header
  bool paper_firmware = false;  ///< device knows only the paper request: poll only, ask the operator
  FrameChoice frame = FrameChoice::automatic;
  int max_consecutive_timeouts = 40;  ///< a run fails after this many missing replies in a row
  /// Identify requests before giving up (8 x 500 ms: a Nano opened over USB
  /// resets itself through DTR and its bootloader takes 1-2 s).
  int identify_attempts = 8;
  /// Flush input and drop half-received bytes before each request (live
  /// ports). The replay driver turns it off: a recorded stream has no gaps.
  bool flush_before_request = true;
  /// Largest stillness sd (deg/s) a calibration may have: nullopt is the
  /// default, derived from the DLPF setting the device identifies
  /// (default_max_stillness_sd_dps, stillness.h); 0 turns the check off.
  std::optional<double> max_stillness_sd_dps;
  /// Calibrations rejected in a row for a run before it fails (>= 0).
  int calibration_retries = 3;
  /// The runs to do, in order; empty means every (N, round) of the campaign.
  /// --resume fills it with the missing ones.
  std::vector<std::pair<int, int>> runs;
};

/// Checks a configuration; invalid_argument names the offending option.
Result<void> validate(const SessionConfig& config);

/// The runs (samples, round) a configuration asks for, in campaign order.
std::vector<std::pair<int, int>> campaign_runs(const SessionConfig& config);

/// A duration in milliseconds as the options spell it ("15", "2.5"): for the
/// messages and the logs' interval_ms.
std::string format_ms(Duration d);

}  // namespace gyro::capture
