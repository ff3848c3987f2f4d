#include "session_config.h"

#include <fmt/format.h>

#include <cmath>

namespace gyro::capture {

std::string format_ms(Duration d) {
  const auto ns = d.count();
  if (ns % 1000000 == 0) return fmt::format("{}", ns / 1000000);
  return fmt::format("{:.6g}", static_cast<double>(ns) * 1e-6);
}

Result<void> validate(const SessionConfig& c) {
  auto bad = [](std::string m) { return make_error(Errc::invalid_argument, std::move(m)); };
  if (c.runs.empty()) {
    if (c.samples.empty()) return bad("--samples: at least one N is needed");
    if (c.rounds < 1) return bad(fmt::format("--rounds: must be >= 1, got {}", c.rounds));
    if (c.first_round < 1) return bad(fmt::format("first round must be >= 1, got {}", c.first_round));
  }
  for (int n : c.samples) {
    if (n < wire::kMinSamples || n > wire::kMaxSamples) {
      return bad(
          fmt::format("--samples: N must be in {}..{}, got {}", wire::kMinSamples, wire::kMaxSamples, n));
    }
  }
  for (auto [n, r] : c.runs) {
    if (n < wire::kMinSamples || n > wire::kMaxSamples || r < 1) {
      return bad(fmt::format("run list: bad run N={} round={}", n, r));
    }
  }
  if (c.readings < 1) return bad(fmt::format("--readings: must be >= 1, got {}", c.readings));
  if (c.interval <= Duration::zero()) return bad("--interval-ms: must be > 0");
  if (c.reply_timeout <= Duration::zero()) return bad("--reply-timeout-ms: must be > 0");
  if (c.reply_timeout > c.interval) {
    return bad(fmt::format("--reply-timeout-ms ({}) must not exceed --interval-ms ({})",
                           format_ms(c.reply_timeout), format_ms(c.interval)));
  }
  if (c.quiet_gap <= Duration::zero()) return bad("quiet gap must be > 0");
  if (c.command_timeout <= Duration::zero()) return bad("command timeout must be > 0");
  if (c.calibration_interval_us < wire::kMinIntervalUs || c.calibration_interval_us > wire::kMaxIntervalUs) {
    return bad(fmt::format("calibration interval must be in {}..{} us, got {}", wire::kMinIntervalUs,
                           wire::kMaxIntervalUs, c.calibration_interval_us));
  }
  if (c.max_consecutive_timeouts < 1) return bad("--max-timeouts: must be >= 1");
  if (c.max_stillness_sd_dps && !(*c.max_stillness_sd_dps >= 0.0 && std::isfinite(*c.max_stillness_sd_dps))) {
    return bad(fmt::format("--max-stillness-sd-dps: must be >= 0 deg/s (0: no check), got {}",
                           *c.max_stillness_sd_dps));
  }
  if (c.calibration_retries < 0) {
    return bad(fmt::format("--calibration-retries: must be >= 0, got {}", c.calibration_retries));
  }
  if (c.identify_attempts < 1) return bad("identify attempts must be >= 1");
  if (c.paper_firmware && c.frame == FrameChoice::extended) {
    return bad("--frame extended needs our firmware; the paper's firmware only answers the paper request");
  }
  if (c.header_byte != wire::kHeaderPaper) {
    if (!c.paper_firmware) {
      return bad(
          "--header-byte other than 0xA5 is for a device speaking only the paper protocol: add "
          "--paper-firmware");
    }
  }
  return {};
}

std::vector<std::pair<int, int>> campaign_runs(const SessionConfig& c) {
  if (!c.runs.empty()) return c.runs;
  std::vector<std::pair<int, int>> runs;
  for (int n : c.samples) {
    for (int r = 0; r < c.rounds; ++r) runs.emplace_back(n, c.first_round + r);
  }
  return runs;
}

}  // namespace gyro::capture
