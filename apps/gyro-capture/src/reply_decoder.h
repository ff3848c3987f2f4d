// reply_decoder.h: bytes from the device -> whole wire frames, for the
// capture session. A thin adapter over libgyro's streaming decoder
// (gyro/frame_decoder.h), which owns the alignment rules: a CRC frame is
// taken when its CRC matches, a paper frame (no CRC) only when what follows
// confirms the alignment (the next byte starts a valid frame, or the line
// went quiet right after it: end_of_burst()). Garbage and lost bytes are
// skipped and counted there, never turned into a value.
//
// What the adapter adds:
// - a configurable paper header byte (`--header-byte`): a device speaking
//   the paper protocol with another agreed header H is decoded by swapping
//   the byte values H and 0xA5 on the way in (a bijection, undone on the
//   frame's two payload bytes), so libgyro's rules apply unchanged. Only for
//   paper-only streams (the session refuses another header otherwise: the
//   swap would break the CRC of extended frames);
// - reset(): drops a half-received frame when the session flushes stale
//   input before a request.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <variant>
#include <vector>

#include "gyro/frame_decoder.h"
#include "gyro/wire.h"

namespace gyro::capture {

/// One decoded device -> PC frame (libgyro's variant of the wire structs).
using Frame = gyro::Frame;

/// Counters of the decoder since construction (reset() keeps them).
struct DecoderCounts {
  std::uint64_t frames = 0;         ///< frames handed out, all kinds
  std::uint64_t skipped_bytes = 0;  ///< bytes that belonged to no frame (garbage, cut frames)
  std::uint64_t resyncs = 0;        ///< times the decoder lost and re-found alignment
  std::uint64_t crc_failures = 0;   ///< CRC frames rejected for a wrong CRC
  std::uint64_t ambiguous = 0;      ///< paper candidates dropped as ambiguous
  std::uint64_t truncated = 0;      ///< frames cut short at a burst end
  std::uint64_t dropped_bytes = 0;  ///< buffered bytes thrown away by reset()
};

/// Streaming decoder of device replies. Move-only.
class ReplyDecoder {
 public:
  /// A decoder whose paper frames start with `paper_header` (0xA5 unless the
  /// device was built with another agreed value).
  explicit ReplyDecoder(std::uint8_t paper_header = wire::kHeaderPaper);
  ReplyDecoder(ReplyDecoder&&) noexcept;
  ReplyDecoder& operator=(ReplyDecoder&&) noexcept;
  ~ReplyDecoder();

  /// Feeds bytes (any chunking); appends the frames they complete to `out`.
  void feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out);

  /// The line went quiet: a paper frame that ends exactly at the last byte
  /// is confirmed and appended to `out`.
  void end_of_burst(std::vector<Frame>& out);

  /// Drops any half-received bytes (counted in dropped_bytes).
  void reset();

  /// The counters so far.
  [[nodiscard]] DecoderCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gyro::capture
