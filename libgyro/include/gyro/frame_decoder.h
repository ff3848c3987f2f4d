// gyro/frame_decoder.h: bytes from the device -> frames, as a stream.
//
// FrameDecoder takes the bytes a serial port delivers, in chunks of any size,
// and hands out the frames of gyro/wire.h it can vouch for; it skips garbage,
// lost bytes and cut frames, and counts what it did (FrameDecoderStats). The
// rules, what a taken frame guarantees and what no decoder can know:
// docs/protocol.md, "Decoding the device's bytes".
//
//   gyro::FrameDecoder dec;
//   std::vector<gyro::DecodedFrame> frames;
//   dec.feed(bytes, frames);          // any chunk
//   dec.end_of_burst(frames);         // the reply window closed
//   for (const auto& f : frames)
//     if (auto* p = std::get_if<gyro::wire::PaperFrame>(&f.frame)) use(gyro::yaw_deg(*p));
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <variant>
#include <vector>

#include "gyro/wire.h"

namespace gyro {

/// The kinds of device -> PC frames, in the order of the Frame variant.
enum class FrameKind : std::uint8_t {
  paper = 0,
  extended,
  identity,
  calibration,
  ack,
  rate,
  temperature,
  imu
};
/// Number of FrameKind values (size of the per-kind counters).
inline constexpr std::size_t kFrameKindCount = 8;

/// One decoded frame's fields; the alternative's index is its FrameKind.
using Frame = std::variant<wire::PaperFrame, wire::ExtendedFrame, wire::IdentityFrame, wire::CalibrationFrame,
                           wire::AckFrame, wire::RateFrame, wire::TemperatureFrame, wire::ImuFrame>;

/// A frame and where it was in the stream.
struct DecodedFrame {
  Frame frame;               ///< the fields
  std::uint64_t offset = 0;  ///< stream position of its first byte (bytes fed before it, from 0)

  /// Which frame this is.
  [[nodiscard]] FrameKind kind() const noexcept { return static_cast<FrameKind>(frame.index()); }
  /// Its size on the wire in bytes, header and CRC included.
  [[nodiscard]] std::size_t size() const noexcept;
};

/// Writes the exact wire bytes of `f` into `out` (at least wire::kMaxFrameSize
/// bytes) and returns their number.
std::size_t encode_frame(const Frame& f, std::uint8_t* out) noexcept;

/// Yaw of a paper frame in degrees (binary16 decoded exactly; NaN while the
/// device calibrates).
double yaw_deg(const wire::PaperFrame& f) noexcept;
/// Yaw of an extended frame in degrees (micro-degrees / 1e6).
double yaw_deg(const wire::ExtendedFrame& f) noexcept;

/// What the decoder did with the bytes it was given. At every moment
/// bytes_fed == bytes_in_frames + bytes_skipped + FrameDecoder::buffered().
struct FrameDecoderStats {
  std::array<std::uint64_t, kFrameKindCount> frames{};  ///< frames handed out, per FrameKind
  std::uint64_t bytes_fed = 0;                          ///< every byte given to feed()
  std::uint64_t bytes_in_frames = 0;                    ///< bytes of the frames handed out
  std::uint64_t bytes_skipped = 0;                      ///< bytes dropped (garbage, rejected or cut frames)
  std::uint64_t resyncs = 0;         ///< runs of consecutive skipped bytes (losses of alignment)
  std::uint64_t crc_failures = 0;    ///< complete CRC frames whose CRC-16 did not match
  std::uint64_t paper_rejected = 0;  ///< paper candidates refused: walk rejected (3), suspect
                                     ///< (2b, 3b), or a strong rival (3c)
  std::uint64_t ambiguous = 0;       ///< weak paper candidates refused because a rival alignment
                                     ///< was as consistent (3c)
  std::uint64_t truncated = 0;       ///< frames incomplete at a burst end or finish()
  std::uint64_t bursts = 0;          ///< end_of_burst() and finish() calls

  /// Sum of `frames`.
  [[nodiscard]] std::uint64_t frames_total() const noexcept;
  /// Frames of one kind.
  [[nodiscard]] std::uint64_t count(FrameKind k) const noexcept {
    return frames[static_cast<std::size_t>(k)];
  }
};

/// The streaming decoder (its rules: docs/protocol.md, "Decoding the
/// device's bytes"; the rule numbers below are that list's). The frames and
/// the statistics are the same for every chunking of the input. Fixed memory
/// (kBufferSize bytes), cheap to copy; no allocation. Not thread-safe (one
/// decoder per port).
class FrameDecoder {
 public:
  /// Paper frames that must line up after a paper candidate before it can be
  /// taken without an anchor (rule 3, WEAK).
  static constexpr std::size_t kPaperLookahead = 4;
  /// Bytes any decision can need: the walk of the farthest rival (5 bytes
  /// later): kPaperLookahead paper frames and a CRC frame.
  static constexpr std::size_t kWindow = 5 + 3 * kPaperLookahead + wire::kMaxFrameSize;
  /// The decoder's fixed buffer.
  static constexpr std::size_t kBufferSize = 3 * wire::kMaxFrameSize;
  static_assert(kWindow <= kBufferSize, "a decision must fit in the buffer");

  /// Decodes `bytes` (any size, any split), calling `on_frame(const
  /// DecodedFrame&)` for every frame taken, in stream order. Bytes that cannot
  /// be decided yet stay buffered (at most kBufferSize).
  template <typename F>
  void feed(std::span<const std::uint8_t> bytes, F&& on_frame) {
    feed_impl(bytes, make_sink(on_frame));
  }
  /// The same, appending the frames to `out`.
  void feed(std::span<const std::uint8_t> bytes, std::vector<DecodedFrame>& out);

  /// The line went quiet (a reply window ended): decides every buffered byte
  /// as described in rule 4 and empties the buffer. Call it at the end of
  /// each reply window, so each reply is decided at once, on its own; without
  /// it a paper frame is handed out only once kPaperLookahead more frames
  /// have arrived.
  template <typename F>
  void end_of_burst(F&& on_frame) {
    burst_impl(make_sink(on_frame));
  }
  /// The same, appending the frames to `out`.
  void end_of_burst(std::vector<DecodedFrame>& out);

  /// End of the stream (call it once the last bytes are fed): the same as
  /// end_of_burst().
  template <typename F>
  void finish(F&& on_frame) {
    burst_impl(make_sink(on_frame));
  }
  /// The same, appending the frames to `out`.
  void finish(std::vector<DecodedFrame>& out);

  /// What happened so far.
  [[nodiscard]] const FrameDecoderStats& stats() const noexcept { return stats_; }
  /// Bytes fed but not decided yet (0 after end_of_burst() / finish()).
  [[nodiscard]] std::size_t buffered() const noexcept { return len_; }
  /// True when the last decision took a frame (or a burst ended, or nothing
  /// was fed yet): the next byte is presumed to start a frame.
  [[nodiscard]] bool synced() const noexcept { return synced_; }
  /// Forgets the buffered bytes and the statistics: a fresh decoder.
  void reset() noexcept { *this = FrameDecoder{}; }

 private:
  // A function_ref to the frame callback: no allocation, no std::function.
  struct Sink {
    void* ctx;
    void (*call)(void* ctx, const DecodedFrame& frame);
  };
  template <typename F>
  static Sink make_sink(F& f) {
    using Fn = std::remove_reference_t<F>;
    return Sink{const_cast<void*>(static_cast<const void*>(&f)),
                [](void* ctx, const DecodedFrame& frame) { (*static_cast<Fn*>(ctx))(frame); }};
  }
  void feed_impl(std::span<const std::uint8_t> bytes, Sink sink);
  void burst_impl(Sink sink);
  // Decides frames in p[0..n) from stream offset `base`; returns the number of
  // bytes decided (taken or skipped). Stops when a decision needs more bytes
  // (never when n >= kWindow) unless `at_end`.
  std::size_t run(const std::uint8_t* p, std::size_t n, std::uint64_t base, bool at_end, Sink sink);
  void skip(std::uint64_t& counter);

  std::array<std::uint8_t, kBufferSize> buf_{};
  std::size_t len_ = 0;
  FrameDecoderStats stats_{};
  std::uint64_t crc_suspect_end_ = 0;    // stream offset: paper candidates before it are refused (rule 2b)
  std::uint64_t paper_suspect_end_ = 0;  // the same, unless anchored by a burst end (rule 3b)
  bool synced_ = true;
  bool skipping_ = false;
};

}  // namespace gyro
