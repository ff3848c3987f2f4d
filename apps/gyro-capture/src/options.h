// options.h: gyro-capture's command line -> a SessionConfig.
//
// The defaults are the paper's protocol: --samples 10,50,100,500,1000
// --rounds 5 --readings 4000 --interval-ms 15 --baud 115200, request byte
// 0x52 ('R'), header byte 0xA5.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"
#include "session.h"

namespace CLI {
class App;
}

namespace gyro::capture {

/// Everything the command line says.
struct CaptureOptions {
  std::string port;     ///< --port PATH (a serial device or the rig's link)
  std::string replay;   ///< --replay FILE (a recorded byte stream)
  std::string out = "runs";  ///< --out DIR
  std::string raw_out;  ///< --raw-out FILE (every byte received)
  std::vector<int> samples{10, 50, 100, 500, 1000};
  int rounds = 5;
  int readings = 4000;
  double interval_ms = 15;
  double reply_timeout_ms = 10;
  int baud = 115200;
  std::string request_byte = "0x52";
  std::string header_byte = "0xA5";
  bool paper_firmware = false;
  std::string frame = "auto";
  bool resume = false;
  int max_timeouts = 40;
  int calibration_interval_us = 5000;
  std::optional<double> max_stillness_sd_dps;  ///< --max-stillness-sd-dps (unset: from the DLPF; 0: off)
  int calibration_retries = 3;                 ///< --calibration-retries
  std::string lock_dir = "/run/lock";  ///< --lock-dir: where LCK..<port> lives
  bool no_prompt = false;              ///< --no-prompt: the paper firmware's resets need no confirmation
  double reconnect_s = 60;             ///< --reconnect-s: how long to wait for a vanished port (0: fail at once)
  bool daemon = false;                 ///< --daemon: no UI, journal-friendly lines
  std::string socket;                  ///< --socket PATH: JSON lines of the live state
  std::string socket_mode = "0660";    ///< --socket-mode: the socket's permissions (octal, parse_mode)
  int max_clients = 32;                ///< --max-clients: socket clients served at once
  bool no_tui = false;                 ///< --no-tui: plain progress lines even on a terminal
  bool tui = false;                    ///< set by main: show the UI (a terminal and not --no-tui)
  double progress_s = 5;               ///< --progress-s: seconds between progress lines (0: none)
};

/// Parses a byte value: "0x52", "82", or one character "R". nullopt when
/// it is none of these or above 255.
std::optional<std::uint8_t> parse_byte(std::string_view text);

/// Parses an octal permission mode ("0660", "660"): 0 to 0777, octal
/// digits only. nullopt for anything else ("0o660", "999", setuid bits).
std::optional<unsigned> parse_mode(std::string_view text);

/// Declares the options on `app`, bound to `opt`.
void add_options(CLI::App& app, CaptureOptions& opt);

/// The session configuration the options describe; invalid_argument naming
/// the option when one is out of its domain.
Result<SessionConfig> make_config(const CaptureOptions& opt);

}  // namespace gyro::capture
