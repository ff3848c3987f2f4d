#include "options.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace gyro::capture {

std::optional<std::uint8_t> parse_byte(std::string_view text) {
  if (text.empty()) return std::nullopt;
  unsigned value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    first += 2;
    base = 16;
  } else if (text.size() == 1 && !(text[0] >= '0' && text[0] <= '9')) {
    return static_cast<std::uint8_t>(text[0]);
  }
  const auto [ptr, ec] = std::from_chars(first, last, value, base);
  if (ec != std::errc{} || ptr != last || value > 255) return std::nullopt;
  return static_cast<std::uint8_t>(value);
}

std::optional<unsigned> parse_mode(std::string_view text) {
  if (text.empty() || text.size() > 4) return std::nullopt;
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 8);
  if (ec != std::errc{} || ptr != text.data() + text.size() || value > 0777) return std::nullopt;
  return value;
}

void add_options(CLI::App& app, CaptureOptions& opt) {
  auto* source = app.add_option_group("source", "where the bytes come from");
  source->add_option("--port", opt.port, "serial device or the virtual rig's link (e.g. /dev/ttyUSB0)");
  source->add_option("--replay", opt.replay, "read the device's bytes from a recorded stream instead of a port")
      ->check(CLI::ExistingFile);
  source->require_option(1);
  app.add_option("--out", opt.out, "directory of the run logs (one campaign at a time in it)")
      ->capture_default_str();
  app.add_option(
      "--raw-out", opt.raw_out,
      "record every byte received to this file (with --resume an existing FILE is kept: into FILE.1, ...)");
  app.add_option("--samples", opt.samples, "N of each condition, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--rounds", opt.rounds, "runs per N")->capture_default_str();
  app.add_option("--readings", opt.readings, "readings per run")->capture_default_str();
  app.add_option("--interval-ms", opt.interval_ms, "poll period, ms (drift-free schedule)")->capture_default_str();
  app.add_option("--reply-timeout-ms", opt.reply_timeout_ms, "reply window after each request, ms")
      ->capture_default_str();
  app.add_option("--baud", opt.baud, "serial speed")->capture_default_str();
  app.add_option("--request-byte", opt.request_byte, "the paper request byte (0x52, 82 or R)")->capture_default_str();
  app.add_option("--header-byte", opt.header_byte, "the paper reply header byte")->capture_default_str();
  app.add_flag("--paper-firmware", opt.paper_firmware,
               "the device only knows the paper request: poll only, the operator resets the board for each N");
  app.add_option("--frame", opt.frame, "reply frame: auto (extended when the firmware offers it), paper, extended")
      ->check(CLI::IsMember({"auto", "paper", "extended"}))
      ->capture_default_str();
  app.add_flag("--resume", opt.resume, "continue a campaign: skip the runs whose log exists");
  app.add_option("--max-timeouts", opt.max_timeouts, "a run fails after this many missing replies in a row")
      ->capture_default_str();
  app.add_option("--calibration-interval-us", opt.calibration_interval_us,
                 "interval between the N calibration samples, us")
      ->capture_default_str();
  app.add_option("--max-stillness-sd-dps", opt.max_stillness_sd_dps,
                 "reject a calibration whose stillness sd is above this, deg/s (default: 4 x the sensor's "
                 "noise at its DLPF setting, 0.28 at DLPF 98 Hz; 0: no check)");
  app.add_option("--calibration-retries", opt.calibration_retries,
                 "recalibrations after a rejected calibration before the run fails")
      ->capture_default_str();
  app.add_option("--lock-dir", opt.lock_dir, "directory of the port's lock file (LCK..<name>)")->capture_default_str();
  app.add_flag("--no-prompt", opt.no_prompt,
               "--paper-firmware: do not wait for the operator (the board is reset by other means)");
  app.add_option("--reconnect-s", opt.reconnect_s,
                 "when the port vanishes, try to reopen it for this long (0: fail at once); the run starts over")
      ->capture_default_str();
  app.add_flag("--daemon", opt.daemon, "no terminal UI; one line per event on stderr (for journald)");
  auto* socket =
      app.add_option("--socket", opt.socket,
                     "publish the live state as JSON lines on this Unix socket (refused when the path "
                     "exists and is not a socket, or another daemon serves it)");
  app.add_option("--socket-mode", opt.socket_mode,
                 "the socket's permissions, octal (0660: its group can attach)")
      ->check([](const std::string& v) {
        return parse_mode(v) ? std::string()
                             : "expected an octal mode from 0 to 0777 (e.g. 0660), got '" + v + "'";
      })
      ->needs(socket)
      ->capture_default_str();
  app.add_option(
         "--max-clients", opt.max_clients,
         "socket clients served at once (fewer if RLIMIT_NOFILE is low); the next is told so and closed")
      ->check(CLI::Range(1, 4096))
      ->needs(socket)
      ->capture_default_str();
  app.add_flag("--no-tui", opt.no_tui, "plain progress lines even on a terminal");
  app.add_option("--progress-s", opt.progress_s, "seconds between progress lines (0: none)")->capture_default_str();
}

Result<SessionConfig> make_config(const CaptureOptions& opt) {
  auto bad = [](std::string m) { return make_error(Errc::invalid_argument, std::move(m)); };
  SessionConfig c;
  c.samples = opt.samples;
  c.rounds = opt.rounds;
  c.readings = opt.readings;
  if (!(opt.interval_ms > 0) || !std::isfinite(opt.interval_ms) || opt.interval_ms > 60000) {
    return bad(fmt::format("--interval-ms: must be in (0, 60000], got {}", opt.interval_ms));
  }
  if (!(opt.reply_timeout_ms > 0) || !std::isfinite(opt.reply_timeout_ms)) {
    return bad(fmt::format("--reply-timeout-ms: must be > 0, got {}", opt.reply_timeout_ms));
  }
  c.interval = Duration(static_cast<std::int64_t>(std::llround(opt.interval_ms * 1e6)));
  c.reply_timeout = Duration(static_cast<std::int64_t>(std::llround(opt.reply_timeout_ms * 1e6)));
  if (c.reply_timeout > c.interval) c.reply_timeout = c.interval;  // the window never outlives the slot
  const auto req = parse_byte(opt.request_byte);
  if (!req) return bad(fmt::format("--request-byte: expected 0x00..0xFF, a number or one character, got '{}'", opt.request_byte));
  const auto hdr = parse_byte(opt.header_byte);
  if (!hdr) return bad(fmt::format("--header-byte: expected 0x00..0xFF, a number or one character, got '{}'", opt.header_byte));
  c.request_byte = *req;
  c.header_byte = *hdr;
  c.paper_firmware = opt.paper_firmware;
  c.frame = opt.frame == "paper" ? FrameChoice::paper
            : opt.frame == "extended" ? FrameChoice::extended
                                      : FrameChoice::automatic;
  c.max_consecutive_timeouts = opt.max_timeouts;
  if (opt.calibration_interval_us < 0 || opt.calibration_interval_us > 65535) {
    return bad(fmt::format("--calibration-interval-us: out of range: {}", opt.calibration_interval_us));
  }
  c.calibration_interval_us = static_cast<std::uint16_t>(opt.calibration_interval_us);
  c.max_stillness_sd_dps = opt.max_stillness_sd_dps;
  c.calibration_retries = opt.calibration_retries;
  if (opt.baud <= 0) return bad(fmt::format("--baud: must be > 0, got {}", opt.baud));
  if (auto ok = validate(c); !ok) return ok.error();
  return c;
}

}  // namespace gyro::capture
