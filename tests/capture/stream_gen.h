// stream_gen.h: makes the byte streams a device would send during a capture
// campaign, from wire.h's encoders, with seeded line faults. Used by the
// fixture generator (make_stream.cpp, whose output is committed under
// tests/capture/fixtures/) and by the tests directly.
//
// A stream for our firmware: IdentityFrame, then per run AckFrame('C', ok),
// CalibrationFrame(N), `readings` poll replies. For the paper's firmware:
// per run `nan_replies` NaN replies (the board calibrating after a reset)
// and then `readings` paper replies. Faults, each at seeded positions:
// garbage bytes between replies, a reply with one byte lost. The truth
// lists every reading value that was sent intact, in order, per run: a
// capture may miss some, but every value it records must be among them, in
// the same order.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gyro/wire.h"

namespace gyro::testgen {

/// A small reproducible PRNG (splitmix64).
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, n).
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
};

struct StreamSpec {
  bool our_firmware = true;  ///< identify + calibrate frames; false: the paper's firmware
  bool extended = false;     ///< extended poll replies (our firmware only)
  std::uint8_t header = wire::kHeaderPaper;
  std::vector<std::pair<int, int>> runs{{10, 1}};  ///< (N, round)
  int readings = 100;
  int nan_replies = 0;       ///< paper firmware: NaN replies at the start of each run
  int garbage_every = 0;     ///< garbage (1..2 random bytes) after every k-th reply; 0: none
  /// Garbage that looks like trouble: half its bytes are header values. false:
  /// uniform random bytes, as line noise is.
  bool garbage_like_headers = true;
  int drop_every = 0;        ///< lose one byte of every k-th reply; 0: none
  int extra_replies = 0;     ///< replies appended after the last run (stale device chatter)
  /// Our firmware: calibrations of a moving sensor (stillness 130 LSB, which
  /// gyro-capture rejects) recorded before each run's used one, as a capture
  /// that retried them records them.
  int moving_calibrations = 0;
  /// Stillness of each run's used calibration, milli-LSB; 0: 850000 + N (the
  /// committed fixtures', recorded before gyro-capture checked it).
  std::uint32_t still_spread_mlsb = 0;
  std::uint32_t t_us_start = 0xFFFF0000u;  ///< device clock of the first reply (near the wrap)
  std::uint64_t seed = 1;
};

/// One value sent intact.
struct SentReading {
  int samples = 0;
  int round = 0;
  double yaw_deg = 0;
  double t_dev_s = 0;  ///< device time since the run's first reply (extended)
};

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::vector<SentReading> truth;  ///< intact readings, in order
  int dropped = 0;                 ///< replies with a byte lost
  int garbage_bytes = 0;
};

inline std::int32_t bias_sum_for(int n) { return static_cast<std::int32_t>(147 * n + n / 3); }

inline Stream make_stream(const StreamSpec& spec) {
  Stream out;
  SplitMix rng{spec.seed};
  std::uint8_t buf[wire::kMaxFrameSize];
  auto put = [&](const std::uint8_t* p, std::size_t n) { out.bytes.insert(out.bytes.end(), p, p + n); };
  if (spec.our_firmware) {
    wire::IdentityFrame id{1, 2, 3, 10, 5000, 0, 1, 0x68, 0};
    wire::encode(id, buf);
    put(buf, wire::kIdentityFrameSize);
  }
  int reply_index = 0;
  auto emit_reply = [&](const std::uint8_t* frame, std::size_t n, bool is_reading, SentReading value) {
    ++reply_index;
    bool dropped = false;
    if (spec.drop_every > 0 && reply_index % spec.drop_every == 0) {
      // Not the last byte: when it equals the next frame's header, that
      // header completes the frame exactly as sent (then it was not lost).
      const std::size_t lost = rng.below(static_cast<std::uint32_t>(n - 1));
      for (std::size_t i = 0; i < n; ++i) {
        if (i != lost) out.bytes.push_back(frame[i]);
      }
      ++out.dropped;
      dropped = true;
    } else {
      put(frame, n);
    }
    if (is_reading && !dropped) out.truth.push_back(value);
    if (spec.garbage_every > 0 && reply_index % spec.garbage_every == 0) {
      // 1 or 2 bytes: 3 bytes starting with 0xA5 would be a well-formed paper
      // frame, which no decoder can tell from a reply.
      const std::uint32_t k = 1 + rng.below(2);
      for (std::uint32_t i = 0; i < k; ++i) {
        // Garbage that looks like trouble: header values half the time.
        const std::uint8_t g = (spec.garbage_like_headers && rng.below(2) == 0) ? static_cast<std::uint8_t>(0xA5 + rng.below(5))
                                                   : static_cast<std::uint8_t>(rng.below(256));
        out.bytes.push_back(g);
        ++out.garbage_bytes;
      }
    }
  };
  for (auto [n, round] : spec.runs) {
    if (spec.our_firmware) {
      for (int m = 0; m <= spec.moving_calibrations; ++m) {
        const bool used = m == spec.moving_calibrations;
        wire::AckFrame ack{wire::kCommandCalibrate, wire::kStatusOk};
        wire::encode(ack, buf);
        put(buf, wire::kAckFrameSize);
        const std::uint32_t spread = !used                      ? 130000u
                                     : spec.still_spread_mlsb > 0 ? spec.still_spread_mlsb
                                                                  : static_cast<std::uint32_t>(850000 + n);
        wire::CalibrationFrame cal{wire::kStatusOk, static_cast<std::uint16_t>(n), 5000, bias_sum_for(n), spread};
        wire::encode(cal, buf);
        put(buf, wire::kCalibrationFrameSize);
      }
    }
    for (int i = 0; i < spec.nan_replies; ++i) {
      wire::encode(wire::PaperFrame{wire::kBinary16QuietNaN}, buf);
      buf[0] = spec.header;
      emit_reply(buf, wire::kPaperFrameSize, false, {});
    }
    std::uint32_t t_us = spec.t_us_start;
    double yaw = 0;
    for (int k = 0; k < spec.readings; ++k) {
      SentReading v;
      v.samples = n;
      v.round = round;
      // A drifting yaw with noise; every 5th value forced to carry 0xA5 in
      // its low byte (paper) or payload (extended), the decoder's hard case.
      yaw += 0.0153 + (static_cast<double>(rng.below(2001)) - 1000.0) * 1e-5;
      if (spec.extended) {
        std::int32_t udeg = static_cast<std::int32_t>(yaw * 1e6);
        if (k % 5 == 0) udeg = static_cast<std::int32_t>((static_cast<std::uint32_t>(udeg) & ~0xFFu) | 0xA5u);
        const std::uint32_t dt = 15000 + rng.below(40);
        if (k > 0) t_us += dt;
        wire::ExtendedFrame f{static_cast<std::uint16_t>(k), t_us, udeg, 0};
        wire::encode(f, buf);
        v.yaw_deg = static_cast<double>(udeg) * 1e-6;
        v.t_dev_s = static_cast<double>(static_cast<std::uint32_t>(t_us - spec.t_us_start)) * 1e-6;
        emit_reply(buf, wire::kExtendedFrameSize, true, v);
      } else {
        std::uint16_t h = wire::binary16_from_float(static_cast<float>(yaw));
        if (k % 5 == 0) h = static_cast<std::uint16_t>((h & 0xFF00u) | 0xA5u);
        wire::encode(wire::PaperFrame{h}, buf);
        buf[0] = spec.header;
        v.yaw_deg = static_cast<double>(wire::float_from_binary16(h));
        emit_reply(buf, wire::kPaperFrameSize, true, v);
      }
    }
  }
  for (int i = 0; i < spec.extra_replies; ++i) {
    wire::encode(wire::PaperFrame{0x3C00}, buf);
    put(buf, wire::kPaperFrameSize);
  }
  return out;
}

}  // namespace gyro::testgen
