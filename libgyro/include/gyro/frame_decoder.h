// gyro/frame_decoder.h: bytes from the device -> frames, as a stream.
//
// FrameDecoder takes the bytes a serial port delivers, in chunks of any size
// (one byte at a time or megabytes: the frames and the statistics are the
// same for every chunking), and hands out the frames of gyro/wire.h that it
// can vouch for. It keeps O(1) memory (kBufferSize bytes), never allocates,
// and survives garbage, lost bytes and cut frames: it skips a byte at a time
// until frames line up again, and counts what it did (FrameDecoderStats).
//
// The rules, chosen so that line noise never yields a value that was not sent
// (and, where the bytes allow two readings, so that the decoder drops rather
// than guesses):
//
//  1. A byte that is no known header (wire::frame_size() == 0) is skipped.
//  2. A frame with a CRC (0xA6..0xAC) is taken when its CRC-16 matches. On a
//     mismatch the decoder counts a CRC failure, skips ONE byte (the frame's
//     first) and rescans from the next, so a frame hidden inside a corrupt
//     one is still found.
//     2b. If the decoder was SYNCED (see below) when that frame failed, its
//     bytes are SUSPECT: they are likely what is left of a damaged frame,
//     and its tail could spell "A5 x y" right before the next real frame. A
//     paper candidate that starts before the failed frame's end is refused
//     (paper_rejected). CRC frames there are still taken on their CRC, and
//     taking one ends the suspicion. A CRC frame cut short by a burst end
//     makes the rest of the burst suspect the same way.
//  3. A paper frame (0xA5 lo hi) has no CRC, so a candidate is CONFIRMED only
//     by what follows it. Walk the chain of frames that starts at the
//     candidate: each next frame must start with a known header; a paper
//     frame leads to the next link; a CRC frame ends the walk. The walk is
//       * STRONG when it reaches a CRC frame whose CRC matches, or, at
//         end_of_burst()/finish(), ends exactly at the last buffered byte (the
//         line went quiet right after a whole frame);
//       * REJECTED when a link starts with a non-header byte, a CRC frame in
//         it fails its CRC, or (at a burst end) it stops inside a frame;
//       * WEAK when kPaperLookahead paper frames after the candidate all line
//         up, with no anchor yet (a long run of paper frames).
//     A rejected candidate is refused: its first byte is skipped
//     (paper_rejected) and the scan goes on with the next byte.
//     3b. A refused candidate's other two bytes are suspect for paper
//     candidates: "A5 lo A5 g1 g2 A5..." reads as a frame and 2 garbage
//     bytes as well as 2 garbage bytes and the frame "A5 g1 g2", so a
//     candidate that starts inside a refused one is refused too, unless it
//     ends exactly at a burst end (a reply ends its window: that is how
//     "A5 A5 lo hi" is read as a stray 0xA5 and a reply). A candidate refused
//     only for this reason does not extend the suspicion.
//     3c. RIVALS. A weak candidate is taken only if no other alignment is
//     consistent too: the walks that start 1 and 2 bytes later, and 4 and 5
//     bytes later (a next frame that lost its header), must all be rejected.
//     When the decoder is SYNCED the +2 alignment (the chain through the hi
//     bytes, see below) is not counted. A rival walk that is weak makes the
//     alignment truly ambiguous: the candidate is refused and counted in
//     `ambiguous`; a strong rival refuses it as paper_rejected. A strong
//     candidate is refused only by a strong walk 1 or 2 bytes later.
//  3d. CONFIRMED CHAIN. SYNCED, a paper candidate whose own walk is rejected
//     is still taken when no lost byte inside it explains the break: the
//     walks 1 and 2 bytes later (where the next frame starts if it lost 2 or
//     1 bytes) break within their first frame, and either the next frame
//     lined up (the break is further on) or the next byte is no header and
//     a chain of 3 frames (or a weak or strong walk) starts 1 or 2 bytes
//     after its end (garbage right after it). So the frames that confirmed
//     the alignment are kept up to the damage, not dropped with it.
//  4. Until enough bytes are in, nothing is decided (the decoder waits), so
//     the chunking never changes a decision. end_of_burst() tells the decoder
//     that the line went quiet: every buffered byte is then decided, a frame
//     still incomplete is dropped (`truncated`, its bytes skipped one at a
//     time as in rule 2), and the next byte is taken to start a new reply
//     (SYNCED). finish() is the same at the end of a stream.
//
// What a taken paper frame guarantees: its 3 bytes are in the stream as
// sent, and right after them comes a header byte, a burst end, or (rule 3d
// only) a byte that is no header followed within 2 bytes by a header byte.
//
// SYNCED means the last decision took a frame (or a burst ended, or nothing
// was fed yet): the next frame is presumed to start right after it. Any
// skipped byte ends it (the decoder is then RESYNCHRONISING).
//
// Why. A lost byte in a stream of paper frames shifts the chain onto the
// frames' lo bytes (noise, rarely a header): the walk breaks within a few
// frames. The dangerous stream is one whose hi bytes are all 0xA5 (a yaw in
// [-0.0234, -0.0195) deg): the chain through the hi bytes is as consistent as
// the true one, and only history tells them apart. SYNCED, the hi-byte chain
// is expected and ignored, while a consistent chain 1 byte later (what one
// inserted byte or two lost bytes look like) is a rival. RESYNCHRONISING,
// every alignment is a rival, so such a stream is dropped (`ambiguous`)
// until the data tells the alignments apart.
//
// Costs and limits (what no decoder can know):
//  * Garbage that is itself a well-formed paper frame ("A5 x y" before a real
//    frame) is taken; a garbage CRC frame passes with probability 2^-16.
//  * In a reply window, noise AFTER the reply is read as described in 3b
//    (the reply is dropped, or, if the bytes also read as noise before a
//    reply, that reply is taken). Noise before the reply is handled.
//  * In a long run of paper frames without end_of_burst(), a frame is handed
//    out only once kPaperLookahead more frames (and the rivals' walks) have
//    arrived. Damage costs the damaged frame and about one frame next to it
//    (rule 3d). Rule 3d reads a byte inserted between a frame's own bytes
//    like garbage right after the frame (on a serial line a frame's bytes
//    follow each other back to back, so noise falls between frames or
//    changes a byte, which no decoder can tell without a CRC). Call
//    end_of_burst() at the end of each reply
//    window: each reply is then decided at once, on its own.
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

/// The streaming decoder (rules in the comment at the top of this header).
/// Cheap to copy; no allocation. Not thread-safe (one decoder per port).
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
  /// as described in rule 4 and empties the buffer.
  template <typename F>
  void end_of_burst(F&& on_frame) {
    burst_impl(make_sink(on_frame));
  }
  /// The same, appending the frames to `out`.
  void end_of_burst(std::vector<DecodedFrame>& out);

  /// End of the stream: the same as end_of_burst().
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
