// The streaming frame decoder (its rules, numbered as in these comments: docs/protocol.md, "Decoding the
// device's bytes").
#include "gyro/frame_decoder.h"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "gyro/binary16.h"

namespace gyro {

namespace {

constexpr std::array<std::size_t, kFrameKindCount> kSizes = {
    wire::kPaperFrameSize, wire::kExtendedFrameSize, wire::kIdentityFrameSize,    wire::kCalibrationFrameSize,
    wire::kAckFrameSize,   wire::kRateFrameSize,     wire::kTemperatureFrameSize, wire::kImuFrameSize};

// The outcome of walking the chain of frames that starts at a position.
// wire::crc16 (CRC-16/CCITT-FALSE) a byte at a time from a table: the same
// function, 8x fewer steps (the decoder checks every header-like byte).
constexpr std::array<std::uint16_t, 256> make_crc16_table() {
  std::array<std::uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i << 8;
    for (int b = 0; b < 8; ++b) c = (c & 0x8000u) ? ((c << 1) ^ 0x1021u) : (c << 1);
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFu);
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kCrc16Table = make_crc16_table();

std::uint16_t crc16(const std::uint8_t* data, std::size_t n) {
  unsigned crc = 0xFFFFu;
  for (std::size_t i = 0; i < n; ++i)
    crc = ((crc << 8) & 0xFFFFu) ^ kCrc16Table[((crc >> 8) ^ data[i]) & 0xFFu];
  return static_cast<std::uint16_t>(crc);
}

// wire::crc_ok for a CRC frame (header known, s = its size, all present).
bool crc_ok(const std::uint8_t* b, std::size_t s) { return wire::get_u16(b + s - 2) == crc16(b, s - 2); }

// strong_crc: reached a CRC frame whose CRC matches; strong_end: ended exactly
// at the last byte of a burst.
enum class Walk : std::uint8_t { need_more, rejected, weak, strong_crc, strong_end };

bool is_strong(Walk w) { return w == Walk::strong_crc || w == Walk::strong_end; }

// Walks frames f0..fD (D = kPaperLookahead) from b[0], with n bytes present.
// f0 may be any frame (a rival's walk starts with a CRC frame sometimes).
Walk walk(const std::uint8_t* b, std::size_t n, bool at_end, std::size_t* lined_up = nullptr) {
  std::size_t q = 0;
  for (std::size_t i = 0; i <= FrameDecoder::kPaperLookahead; ++i) {
    if (lined_up != nullptr) *lined_up = i;
    if (q == n) {
      if (!at_end) return Walk::need_more;
      return i == 0 ? Walk::rejected : Walk::strong_end;  // ends right where the line went quiet
    }
    const std::uint8_t h = b[q];
    const std::size_t s = wire::frame_size(h);
    if (s == 0) return Walk::rejected;
    if (q + s > n) return at_end ? Walk::rejected : Walk::need_more;
    if (h != wire::kHeaderPaper) return crc_ok(b + q, s) ? Walk::strong_crc : Walk::rejected;
    q += s;
  }
  if (at_end && q == n) return Walk::strong_end;
  return Walk::weak;
}

// The walk that starts `r` bytes into b[0..m), the rivals' walks (rules 3c
// and 3d): from past the bytes present it needs more, or, at a burst end,
// there is no frame there (rejected, nothing lined up).
Walk walk_from(const std::uint8_t* b, std::size_t m, std::size_t r, bool at_end,
               std::size_t* lined_up = nullptr) {
  if (r >= m) {
    if (lined_up != nullptr) *lined_up = 0;
    return at_end ? Walk::rejected : Walk::need_more;
  }
  return walk(b + r, m - r, at_end, lined_up);
}

enum class Keep : std::uint8_t { need_more, no, yes };

// Rule 3d: a synced paper frame whose own walk broke after it lined up with
// the next frame is kept when no lost byte inside it explains the break:
// the walks that start 1 and 2 bytes later (where the next frame would start
// had it lost 2 or 1 bytes) both break at once (at most their first frame).
Keep keep_in_confirmed_chain(const std::uint8_t* b, std::size_t m, bool at_end, std::size_t lined_up_own) {
  if (lined_up_own < 2) {
    // Broken right after it: kept only when the next byte is no header (a
    // failed CRC frame there makes what follows suspect, rule 2b) and the
    // stream goes on as a chain of its own 1 or 2 bytes after its end
    // (garbage after it).
    if (m <= wire::kPaperFrameSize) return at_end ? Keep::no : Keep::need_more;
    if (wire::frame_size(b[wire::kPaperFrameSize]) != 0) return Keep::no;
    bool resumes = false;
    for (const std::size_t r : {std::size_t{4}, std::size_t{5}}) {
      std::size_t lined_up = 0;
      const Walk rw = walk_from(b, m, r, at_end, &lined_up);
      if (rw == Walk::need_more) return Keep::need_more;
      resumes = resumes || rw != Walk::rejected || lined_up >= 3;
    }
    if (!resumes) return Keep::no;
  }
  for (const std::size_t r : {std::size_t{1}, std::size_t{2}}) {
    std::size_t lined_up = 0;
    const Walk rw = walk_from(b, m, r, at_end, &lined_up);
    if (rw == Walk::need_more) return Keep::need_more;
    if (rw != Walk::rejected || lined_up > 1) return Keep::no;
  }
  return Keep::yes;
}

// The fields of a whole frame whose CRC was checked already: the byte
// layouts of wire.h's decode() functions (which check the CRC once more).
// The tests re-encode every decoded frame and compare with the bytes sent.
Frame decode_frame(const std::uint8_t* b) {
  switch (b[0]) {
    case wire::kHeaderExtended:
      return wire::ExtendedFrame{wire::get_u16(b + 1), wire::get_u32(b + 3), wire::get_i32(b + 7), b[11]};
    case wire::kHeaderIdentity:
      return wire::IdentityFrame{b[1], b[2],  b[3], wire::get_u16(b + 4), wire::get_u16(b + 6), b[8],
                                 b[9], b[10], b[11]};
    case wire::kHeaderCalibration:
      return wire::CalibrationFrame{b[1], wire::get_u16(b + 2), wire::get_u16(b + 4), wire::get_i32(b + 6),
                                    wire::get_u32(b + 10)};
    case wire::kHeaderAck:
      return wire::AckFrame{b[1], b[2]};
    case wire::kHeaderRate:
      return wire::RateFrame{wire::get_u16(b + 1), wire::get_i16(b + 3)};
    case wire::kHeaderTemperature:
      return wire::TemperatureFrame{wire::get_i16(b + 1), wire::get_i16(b + 3), b[5], b[6]};
    case wire::kHeaderImu:
      return wire::ImuFrame{wire::get_u16(b + 1),
                            {wire::get_i16(b + 3), wire::get_i16(b + 5), wire::get_i16(b + 7)},
                            wire::get_i16(b + 9),
                            {wire::get_i16(b + 11), wire::get_i16(b + 13), wire::get_i16(b + 15)}};
    default:
      return wire::PaperFrame{wire::get_u16(b + 1)};
  }
}

}  // namespace

std::size_t DecodedFrame::size() const noexcept { return kSizes[frame.index()]; }

std::size_t encode_frame(const Frame& f, std::uint8_t* out) noexcept {
  std::visit([out](const auto& frame) { wire::encode(frame, out); }, f);
  return kSizes[f.index()];
}

double yaw_deg(const wire::PaperFrame& f) noexcept { return binary16_to_double(f.yaw_binary16); }
double yaw_deg(const wire::ExtendedFrame& f) noexcept { return static_cast<double>(f.yaw_udeg) / 1e6; }

std::uint64_t FrameDecoderStats::frames_total() const noexcept {
  std::uint64_t sum = 0;
  for (std::uint64_t c : frames) sum += c;
  return sum;
}

void FrameDecoder::skip(std::uint64_t& counter) {
  ++counter;
  ++stats_.bytes_skipped;
  if (!skipping_) {
    ++stats_.resyncs;
    skipping_ = true;
  }
  synced_ = false;
}

std::size_t FrameDecoder::run(const std::uint8_t* p, std::size_t n, std::uint64_t base, bool at_end,
                              Sink sink) {
  std::uint64_t garbage = 0;  // skipped bytes that are no header: counted in bytes_skipped only
  std::size_t i = 0;
  while (i < n) {
    const std::uint8_t* b = p + i;
    const std::size_t m = n - i;
    const std::uint64_t pos = base + i;
    const std::uint8_t h = b[0];
    const std::size_t s = wire::frame_size(h);
    if (s == 0) {  // rule 1
      skip(garbage);
      ++i;
      continue;
    }
    if (m < s) {  // rule 4: wait, or drop at a burst end
      if (!at_end) break;
      if (h != wire::kHeaderPaper && synced_) crc_suspect_end_ = base + n;  // rule 2b
      skip(stats_.truncated);
      ++i;
      continue;
    }
    if (h != wire::kHeaderPaper) {  // rule 2
      if (!crc_ok(b, s)) {
        if (synced_) crc_suspect_end_ = pos + s;  // rule 2b
        skip(stats_.crc_failures);
        ++i;
        continue;
      }
      crc_suspect_end_ = 0;          // aligned here: nothing before is suspect any more
    } else {                         // rule 3
      if (pos < crc_suspect_end_) {  // rule 2b: maybe the remains of a damaged frame
        skip(stats_.paper_rejected);
        ++i;
        continue;
      }
      std::size_t lined_up = 0;
      const Walk w = walk(b, m, at_end, &lined_up);
      if (w == Walk::need_more) break;
      bool kept = false;
      if (w == Walk::rejected && synced_ && lined_up >= 1 && pos >= paper_suspect_end_) {
        const Keep k = keep_in_confirmed_chain(b, m, at_end, lined_up);
        if (k == Keep::need_more) break;
        kept = k == Keep::yes;
      }
      if (w == Walk::rejected && !kept) {
        paper_suspect_end_ = pos + s;  // rule 3b
        skip(stats_.paper_rejected);
        ++i;
        continue;
      }
      if (pos < paper_suspect_end_ && w != Walk::strong_end) {  // rule 3b, not extended
        skip(stats_.paper_rejected);
        ++i;
        continue;
      }
      // Rivals (rule 3c). A weak candidate: the other two alignments, each
      // tried from the candidate's next byte and from the same place in the
      // next frame (a frame that lost its header); synced, the hi bytes'
      // alignment (+2) is no rival. A strong candidate: a strong walk 1 or
      // 2 bytes later.
      static constexpr std::size_t kRivalsHunting[] = {1, 2, 4, 5};
      static constexpr std::size_t kRivalsSynced[] = {1, 4};
      static constexpr std::size_t kRivalsStrong[] = {1, 2};
      std::span<const std::size_t> rivals = kRivalsStrong;
      if (w == Walk::weak) rivals = synced_ ? std::span<const std::size_t>(kRivalsSynced) : kRivalsHunting;
      bool need_more = false;
      bool rival_strong = false;
      bool rival_weak = false;
      for (const std::size_t r : rivals) {
        const Walk rw = walk_from(b, m, r, at_end);
        need_more = need_more || rw == Walk::need_more;
        rival_strong = rival_strong || is_strong(rw);
        rival_weak = rival_weak || rw == Walk::weak;
      }
      if (need_more) break;  // decide with every rival known, so chunking never matters
      if (rival_strong || (w == Walk::weak && rival_weak)) {
        paper_suspect_end_ = pos + s;  // rule 3b
        skip(rival_strong ? stats_.paper_rejected : stats_.ambiguous);
        ++i;
        continue;
      }
    }
    // Take the frame.
    const DecodedFrame frame{decode_frame(b), pos};
    ++stats_.frames[frame.frame.index()];
    stats_.bytes_in_frames += s;
    synced_ = true;
    skipping_ = false;
    sink.call(sink.ctx, frame);
    i += s;
  }
  assert(at_end ? i == n : n - i < kWindow);
  return i;
}

void FrameDecoder::feed_impl(std::span<const std::uint8_t> bytes, Sink sink) {
  stats_.bytes_fed += bytes.size();
  const std::uint8_t* in = bytes.data();
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  // Bytes left from the last call: top the buffer up and decide there until
  // every old byte is decided, then go on in the caller's bytes (no copy).
  while (len_ > 0 && i < n) {
    const std::size_t old = len_;
    const std::size_t take = std::min(kBufferSize - len_, n - i);
    std::memcpy(buf_.data() + len_, in + i, take);
    len_ += take;
    i += take;
    const std::size_t used =
        run(buf_.data(), len_, stats_.bytes_in_frames + stats_.bytes_skipped, false, sink);
    if (used >= old) {
      i -= len_ - used;  // the undecided rest of the buffer is the caller's bytes before `i`
      len_ = 0;
      break;
    }
    std::memmove(buf_.data(), buf_.data() + used, len_ - used);
    len_ -= used;
  }
  if (len_ == 0 && i < n) {
    i += run(in + i, n - i, stats_.bytes_in_frames + stats_.bytes_skipped, false, sink);
    const std::size_t rest = n - i;  // < kWindow <= kBufferSize
    std::memcpy(buf_.data(), in + i, rest);
    len_ = rest;
  }
}

void FrameDecoder::burst_impl(Sink sink) {
  const std::size_t used = run(buf_.data(), len_, stats_.bytes_in_frames + stats_.bytes_skipped, true, sink);
  (void)used;
  assert(used == len_);
  len_ = 0;
  synced_ = true;
  skipping_ = false;
  ++stats_.bursts;
}

namespace {
struct Append {
  std::vector<DecodedFrame>* out;
  void operator()(const DecodedFrame& f) const { out->push_back(f); }
};
}  // namespace

void FrameDecoder::feed(std::span<const std::uint8_t> bytes, std::vector<DecodedFrame>& out) {
  Append a{&out};
  feed(bytes, a);
}
void FrameDecoder::end_of_burst(std::vector<DecodedFrame>& out) {
  Append a{&out};
  end_of_burst(a);
}
void FrameDecoder::finish(std::vector<DecodedFrame>& out) {
  Append a{&out};
  finish(a);
}

}  // namespace gyro
