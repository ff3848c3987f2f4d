// protocol_replay.cpp: see gyro/protocol_replay.h.
#include "gyro/protocol_replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "gyro/aggregate.h"
#include "gyro/binary16.h"
#include "gyro/drift.h"
#include "gyro/fit.h"
#include "gyro/wire.h"
#include "gyro/yaw_integrator.h"

namespace gyro {

namespace {

Error bad(std::string message) { return Error{Errc::invalid_argument, std::move(message)}; }

std::string ms_text(std::uint32_t us) { return fmt::format("{:g} ms", us / 1000.0); }

/// "1, 2, 3, 4, 5, ... 60 ms": the possible intervals, shortened.
std::string intervals_text(std::uint32_t step_us) {
  const std::vector<std::uint32_t> all = possible_calibration_intervals_us(step_us);
  if (all.empty()) return "none (the step is longer than 60 ms)";
  std::string out;
  const std::size_t shown = std::min<std::size_t>(all.size(), 6);
  for (std::size_t i = 0; i < shown; ++i) out += fmt::format("{}{:g}", i ? ", " : "", all[i] / 1000.0);
  if (all.size() > shown) out += fmt::format(", ... {:g}", all.back() / 1000.0);
  return out + " ms";
}

Result<void> check_protocol(const ReplayProtocol& p, std::uint32_t step_us) {
  if (p.samples.empty()) return bad("replay: --samples: at least one N is needed");
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    const int n = p.samples[i];
    if (n < static_cast<int>(wire::kMinSamples) || n > static_cast<int>(wire::kMaxSamples))
      return bad(fmt::format("replay: --samples: N must be in {}..{}, got {}", wire::kMinSamples,
                             wire::kMaxSamples, n));
    for (std::size_t j = 0; j < i; ++j)
      if (p.samples[j] == n) return bad(fmt::format("replay: --samples: N = {} is given twice", n));
  }
  if (p.readings < 2) return bad(fmt::format("replay: --readings: must be >= 2, got {}", p.readings));
  if (p.rounds < 1) return bad(fmt::format("replay: --rounds: must be >= 1, got {}", p.rounds));
  if (p.fs_sel > 3) return bad(fmt::format("replay: FS_SEL must be 0..3, got {}", p.fs_sel));
  if (p.reading_interval_us == 0) return bad("replay: --interval-ms: must be > 0");
  if (!std::isfinite(p.target_deg)) return bad("replay: the target angle must be finite");
  if (p.calibration_interval_us == 0 || p.calibration_interval_us % step_us != 0) {
    return bad(fmt::format(
        "replay: --calibration-interval-ms {:g}: not a multiple of the recording's step ({}): the N "
        "calibration samples must be slots of the recording; possible: {}",
        p.calibration_interval_us / 1000.0, ms_text(step_us), intervals_text(step_us)));
  }
  return {};
}

/// The yaw a reading reports, deg, as the frame converts it.
double reading_deg(const YawIntegrator& in, ReplayYaw yaw) {
  if (yaw == ReplayYaw::binary16) return binary16_to_double(wire::binary16_from_float(in.yaw_deg()));
  return in.yaw_udeg() * 1e-6;
}

/// Slots one run takes at N: the calibration's (N - 1) M + 1, then up to
/// the last reading's time.
std::uint64_t window_slots(int n, std::uint32_t stride, const ReplayProtocol& p, std::uint32_t step_us) {
  const std::uint64_t last_reading_us = static_cast<std::uint64_t>(p.readings - 1) * p.reading_interval_us;
  return static_cast<std::uint64_t>(n - 1) * stride + 1 + last_reading_us / step_us;
}

/// Replays one window starting at slot `s`; the caller made sure every slot
/// is there.
Result<LinearFit> replay_window(const RateSeries& series, std::uint64_t s, int n, std::uint32_t stride,
                                const ReplayProtocol& p) {
  const std::int16_t* raw = series.raw_lsb.data() + s;
  std::int32_t bias_sum = 0;  // |sum| <= 65535 * 32768 < 2^31, as fw_bias.cpp
  for (int i = 0; i < n; ++i) bias_sum += raw[static_cast<std::uint64_t>(i) * stride];
  const std::uint64_t done = static_cast<std::uint64_t>(n - 1) * stride;  // the N-th sample's slot
  const std::uint32_t step = series.step_us;
  YawIntegrator in;
  // Device time as micros(): slot j of the window is j * step (wraps like micros()).
  in.reset(bias_sum, static_cast<std::uint16_t>(n), static_cast<std::uint32_t>(done * step), p.fs_sel);
  StreamingLineFit fit;
  std::uint64_t j = done;  // slots integrated so far end here
  for (int k = 0; k < p.readings; ++k) {
    const std::uint64_t t_us = static_cast<std::uint64_t>(k) * p.reading_interval_us;
    const std::uint64_t last = done + t_us / step;  // the last slot at or before the reading
    for (++j; j <= last; ++j) in.step(raw[j], static_cast<std::uint32_t>(j * step));
    --j;
    fit.add(static_cast<double>(t_us) * 1e-6, drift_error_deg(reading_deg(in, p.yaw), p.target_deg));
  }
  return fit.result();
}

}  // namespace

RateSeriesBuilder::RateSeriesBuilder(std::string source, std::uint32_t step_us, double lsb_per_dps)
    : lsb_per_dps_(lsb_per_dps), step_s_(step_us * 1e-6) {
  series_.source = std::move(source);
  series_.step_us = step_us;
}

Result<void> RateSeriesBuilder::add(double t_s, double rate_dps) {
  const std::uint64_t row = rows_ + 1;
  if (!std::isfinite(t_s))
    return bad(fmt::format("{}: row {}: the time {} is not a number", series_.source, row, t_s));
  if (rows_ == 0) series_.t0_s = t_s;
  const double pos = (t_s - series_.t0_s) / step_s_;
  const double slot_d = std::nearbyint(pos);
  if (std::fabs(pos - slot_d) > 0.25 || slot_d < 0) {
    return bad(
        fmt::format("{}: row {}: t_s = {} s is {:.2f} steps off the {} grid of the recording (irregular "
                    "timestamps); resample it first ('gyro-report allan --resample'), then replay the result",
                    series_.source, row, t_s, pos - slot_d, ms_text(series_.step_us)));
  }
  if (slot_d >= static_cast<double>(kMaxRateSeriesSlots)) {
    return bad(
        fmt::format("{}: row {}: t_s = {} s is slot {:.0f} of the {} grid, beyond the {} slots a series "
                    "holds (a clock jump?); split the recording into files at the jump",
                    series_.source, row, t_s, slot_d, ms_text(series_.step_us), kMaxRateSeriesSlots));
  }
  const auto slot = static_cast<std::uint64_t>(slot_d);
  const std::uint64_t next = series_.raw_lsb.size();
  if (rows_ != 0 && slot < next) {
    return bad(
        fmt::format("{}: row {}: t_s = {} s is not after the previous row's slot (time goes back "
                    "or repeats); a recording must be in time order",
                    series_.source, row, t_s));
  }
  std::int16_t value = 0;
  bool lost = std::isnan(rate_dps);
  if (!lost) {
    const double lsb = std::nearbyint(rate_dps * lsb_per_dps_);
    if (!(std::fabs(lsb) <= 32768.0) || lsb > 32767.0) {
      return bad(
          fmt::format("{}: row {}: rate {} deg/s is {} LSB at {} LSB per deg/s, beyond the sensor's "
                      "int16 output",
                      series_.source, row, rate_dps, lsb, lsb_per_dps_));
    }
    value = static_cast<std::int16_t>(lsb);
  }
  series_.gap_slots += slot - next;
  series_.raw_lsb.resize(slot, 0);
  series_.missing.resize(slot, 1);
  series_.raw_lsb.push_back(value);
  series_.missing.push_back(lost ? 1 : 0);
  if (lost) ++series_.lost_slots;
  ++rows_;
  return {};
}

RateSeries RateSeriesBuilder::finish() {
  RateSeries out = std::move(series_);
  series_ = RateSeries{};
  series_.step_us = out.step_us;
  rows_ = 0;
  return out;
}

std::vector<std::uint32_t> possible_calibration_intervals_us(std::uint32_t step_us) {
  std::vector<std::uint32_t> out;
  if (step_us == 0) return out;
  for (std::uint32_t v = step_us; v <= wire::kMaxIntervalUs; v += step_us)
    if (v >= wire::kMinIntervalUs) out.push_back(v);
  return out;
}

Result<ReplayResult> replay_protocol(std::span<const RateSeries> series, const ReplayProtocol& protocol) {
  if (series.empty()) return bad("replay: no recording given");
  const std::uint32_t step = series.front().step_us;
  if (step == 0) return bad(fmt::format("replay: {}: the step is 0", series.front().source));
  for (const RateSeries& s : series) {
    if (s.step_us != step) {
      return bad(
          fmt::format("replay: {} has a {} step but {} a {} step; replay recordings of one step "
                      "together",
                      s.source, ms_text(s.step_us), series.front().source, ms_text(step)));
    }
    if (s.missing.size() != s.raw_lsb.size())
      return bad(fmt::format("replay: {}: inconsistent series", s.source));
  }
  if (auto c = check_protocol(protocol, step); !c) return std::move(c).error();

  ReplayResult out;
  out.step_us = step;
  out.calibration_stride = protocol.calibration_interval_us / step;
  // Missing slots before each slot, so a window's check is O(1).
  std::vector<std::vector<std::uint64_t>> missing_before(series.size());
  for (std::size_t f = 0; f < series.size(); ++f) {
    std::vector<std::uint64_t>& m = missing_before[f];
    m.resize(series[f].missing.size() + 1);
    m[0] = 0;
    for (std::size_t i = 0; i < series[f].missing.size(); ++i) m[i + 1] = m[i] + series[f].missing[i];
  }

  for (int n : protocol.samples) {
    ReplayCondition c;
    c.samples = n;
    c.window_slots = window_slots(n, out.calibration_stride, protocol, step);
    c.window_s = static_cast<double>(c.window_slots) * step * 1e-6;
    const std::uint64_t stride =
        protocol.overlap == ReplayOverlap::none ? c.window_slots : (c.window_slots + 1) / 2;
    std::uint64_t longest = 0;
    for (std::size_t f = 0; f < series.size(); ++f) {
      const RateSeries& s = series[f];
      const std::uint64_t slots = s.raw_lsb.size();
      longest = std::max(longest, slots);
      for (std::uint64_t start = 0, w = 1; start + c.window_slots <= slots; start += stride, ++w) {
        ++c.windows;
        if (missing_before[f][start + c.window_slots] != missing_before[f][start]) {
          ++c.skipped_windows;
          continue;
        }
        auto line = replay_window(s, start, n, out.calibration_stride, protocol);
        if (!line) {
          return Error{line.error().code, fmt::format("replay: {}: window {}, N = {}: cannot fit the drift "
                                                      "error: {}",
                                                      s.source, w, n, line.error().message)};
        }
        const double t_start = s.t0_s + static_cast<double>(start) * step * 1e-6;
        const double t_end = t_start + static_cast<double>(c.window_slots - 1) * step * 1e-6;
        const int round = static_cast<int>(c.runs.size()) + 1;
        c.runs.push_back(RunFit::from_fit(
            n, round, *line,
            fmt::format("{}: window {} (t = {:.3f}..{:.3f} s)", s.source, w, t_start, t_end)));
        c.run_series.push_back(f);
        c.run_start_s.push_back(t_start);
      }
    }
    if (c.windows == 0) {
      c.too_short = fmt::format(
          "N = {}: the record ({:.3f} s, the longest file) is shorter than one run ({:.3f} s: {} calibration "
          "samples {} apart and {} readings {} apart)",
          n, static_cast<double>(longest) * step * 1e-6, c.window_s, n,
          ms_text(protocol.calibration_interval_us), protocol.readings,
          ms_text(protocol.reading_interval_us));
    }
    const std::size_t r = static_cast<std::size_t>(protocol.rounds);
    std::vector<double> maxima;
    for (std::size_t g = 0; g + r <= c.runs.size(); g += r) {
      double m = -std::numeric_limits<double>::infinity();
      for (std::size_t i = g; i < g + r; ++i) m = std::max(m, c.runs[i].slope_dps);
      c.groups.push_back({static_cast<int>(g) + 1, m});
      maxima.push_back(m);
    }
    if (!maxima.empty()) {
      auto sum = summarize(maxima);
      if (!sum) return std::move(sum).error();
      c.max_over_rounds_mean_dps = sum->mean;
      c.max_over_rounds_se_dps = sum->standard_error;
    }
    out.conditions.push_back(std::move(c));
  }
  return out;
}

}  // namespace gyro
