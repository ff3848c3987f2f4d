// Fuzz target for the streaming frame decoder (gyro/frame_decoder.h).
//
// Input: byte 0 seeds the chunk sizes, byte 1 sets how often the line "goes
// quiet" (end_of_burst), the rest is the byte stream. The stream is decoded
// three times with the same burst ends: in chunks chosen by byte 0, one byte
// at a time, and one call per burst. Any broken promise aborts
// (__builtin_trap), as does anything ASan/UBSan catch:
//   * the three decodings give the same frames (offset, kind, bytes) and the
//     same statistics: the chunking never matters;
//   * at every moment bytes_fed == bytes_in_frames + bytes_skipped +
//     buffered() and buffered() <= kBufferSize; 0 after finish();
//   * frames come in stream order without overlap, and each re-encodes to
//     exactly the input bytes at its offset (so every CRC frame's CRC is
//     right there in the input);
//   * a paper frame is followed by a known header byte, or ends exactly at a
//     burst end or the end of the stream (rule 3: never taken otherwise);
//   * the counters add up (per-kind sums, bytes in frames, resync runs).
// Seeds: fuzz/corpus/frame_decoder/ (clean streams of every kind, garbage,
// a lost byte, "A5 A5 lo hi"), each with the 2 control bytes in front.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "gyro/frame_decoder.h"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

struct Run {
  std::vector<gyro::DecodedFrame> frames;
  gyro::FrameDecoderStats stats;
};

// Feeds data[0..n) in pieces: `piece(i, end)` gives the size of the next
// piece starting at i, never past `end` (the next burst end).
template <typename Piece>
Run decode(const std::uint8_t* data, std::size_t n, const std::vector<std::size_t>& burst_ends, Piece piece) {
  gyro::FrameDecoder dec;
  Run run;
  std::size_t i = 0;
  std::size_t b = 0;
  while (i < n) {
    const std::size_t end = b < burst_ends.size() ? burst_ends[b] : n;
    while (i < end) {
      const std::size_t k = std::clamp<std::size_t>(piece(i, end), 1, end - i);
      dec.feed(std::span<const std::uint8_t>(data + i, k), run.frames);
      i += k;
      const auto& s = dec.stats();
      check(s.bytes_fed == i);
      check(s.bytes_fed == s.bytes_in_frames + s.bytes_skipped + dec.buffered());
      check(dec.buffered() <= gyro::FrameDecoder::kBufferSize);
    }
    if (b < burst_ends.size()) {
      dec.end_of_burst(run.frames);
      check(dec.buffered() == 0);
      ++b;
    }
  }
  dec.finish(run.frames);
  check(dec.buffered() == 0);
  run.stats = dec.stats();
  return run;
}

bool same_stats(const gyro::FrameDecoderStats& a, const gyro::FrameDecoderStats& b) {
  return a.frames == b.frames && a.bytes_fed == b.bytes_fed && a.bytes_in_frames == b.bytes_in_frames &&
         a.bytes_skipped == b.bytes_skipped && a.resyncs == b.resyncs && a.crc_failures == b.crc_failures &&
         a.paper_rejected == b.paper_rejected && a.ambiguous == b.ambiguous && a.truncated == b.truncated &&
         a.bursts == b.bursts;
}

void check_same(const Run& a, const Run& b) {
  check(a.frames.size() == b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    check(a.frames[i].offset == b.frames[i].offset);
    check(a.frames[i].kind() == b.frames[i].kind());
    std::uint8_t x[gyro::wire::kMaxFrameSize];
    std::uint8_t y[gyro::wire::kMaxFrameSize];
    const std::size_t nx = gyro::encode_frame(a.frames[i].frame, x);
    const std::size_t ny = gyro::encode_frame(b.frames[i].frame, y);
    check(nx == ny && std::memcmp(x, y, nx) == 0);
  }
  check(same_stats(a.stats, b.stats));
}

void check_frames(const Run& run, const std::uint8_t* data, std::size_t n,
                  const std::vector<std::size_t>& burst_ends) {
  std::uint64_t next_free = 0;
  std::uint64_t in_frames = 0;
  std::array<std::uint64_t, gyro::kFrameKindCount> per_kind{};
  for (const auto& f : run.frames) {
    const std::size_t size = f.size();
    check(f.offset >= next_free);
    check(f.offset + size <= n);
    std::uint8_t bytes[gyro::wire::kMaxFrameSize];
    check(gyro::encode_frame(f.frame, bytes) == size);
    check(std::memcmp(bytes, data + f.offset, size) == 0);
    check(gyro::wire::frame_size(data[f.offset]) == size);
    check(gyro::wire::crc_ok(data + f.offset));
    if (f.kind() == gyro::FrameKind::paper) {
      const std::uint64_t after = f.offset + size;
      const bool at_burst_end =
          after == n || std::find(burst_ends.begin(), burst_ends.end(), after) != burst_ends.end();
      // What follows a taken paper frame (gyro/frame_decoder.h): a header, a
      // burst end, or (rule 3d) garbage with a header 1 or 2 bytes later.
      auto header_at = [&](std::uint64_t k) { return k < n && gyro::wire::frame_size(data[k]) != 0; };
      check(at_burst_end || header_at(after) || header_at(after + 1) || header_at(after + 2));
    }
    next_free = f.offset + size;
    in_frames += size;
    ++per_kind[static_cast<std::size_t>(f.kind())];
  }
  const auto& s = run.stats;
  check(s.frames == per_kind);
  check(s.frames_total() == run.frames.size());
  check(s.bytes_in_frames == in_frames);
  check(s.bytes_fed == n);
  check(s.bytes_skipped == n - in_frames);
  check(s.resyncs <= s.bytes_skipped);
  check(s.resyncs <= s.frames_total() + s.bursts);  // a run of skips ends at a frame or a burst end
  check(s.crc_failures + s.paper_rejected + s.ambiguous + s.truncated <= s.bytes_skipped);
  check(s.bursts == burst_ends.size() + 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* input, std::size_t size) {
  if (size < 2) return 0;
  std::uint32_t state = 0x9E3779B9u ^ input[0];
  auto next = [&state] {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  };
  const unsigned burst_rate = input[1];  // 0: no bursts; 255: a burst end after nearly every byte
  const std::uint8_t* data = input + 2;
  const std::size_t n = size - 2;

  std::vector<std::size_t> burst_ends;
  if (burst_rate != 0) {
    for (std::size_t i = 1; i < n; ++i) {
      if (next() % 2048u < burst_rate) burst_ends.push_back(i);  // up to 1 in 8 bytes
    }
  }

  const Run chunked = decode(data, n, burst_ends, [&](std::size_t, std::size_t) {
    const std::uint32_t r = next();
    return (r & 0x100u) ? std::size_t{1} + (r & 0x3Fu) : std::size_t{1} + (r & 0xFFFu);
  });
  check_frames(chunked, data, n, burst_ends);
  const Run bytewise = decode(data, n, burst_ends, [](std::size_t, std::size_t) { return std::size_t{1}; });
  check_same(chunked, bytewise);
  const Run whole = decode(data, n, burst_ends, [](std::size_t i, std::size_t end) { return end - i; });
  check_same(chunked, whole);
  return 0;
}
