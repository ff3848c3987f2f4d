#include "reply_decoder.h"

#include <utility>

namespace gyro::capture {

struct ReplyDecoder::Impl {
  FrameDecoder decoder;
  std::uint8_t header = wire::kHeaderPaper;
  DecoderCounts base;  ///< counts of decoders before the last reset()
  std::vector<DecodedFrame> scratch;
  std::vector<std::uint8_t> swapped;

  [[nodiscard]] std::uint8_t swap(std::uint8_t b) const noexcept {
    if (b == header) return wire::kHeaderPaper;
    if (b == wire::kHeaderPaper) return header;
    return b;
  }
  void emit(std::vector<Frame>& out) {
    for (DecodedFrame& f : scratch) {
      if (header != wire::kHeaderPaper) {
        if (auto* p = std::get_if<wire::PaperFrame>(&f.frame)) {
          const auto lo = swap(static_cast<std::uint8_t>(p->yaw_binary16 & 0xFFu));
          const auto hi = swap(static_cast<std::uint8_t>(p->yaw_binary16 >> 8));
          p->yaw_binary16 = static_cast<std::uint16_t>(lo | (hi << 8));
        }
      }
      out.push_back(f.frame);
    }
    scratch.clear();
  }
};

ReplyDecoder::ReplyDecoder(std::uint8_t paper_header) : impl_(std::make_unique<Impl>()) {
  impl_->header = paper_header;
}
ReplyDecoder::ReplyDecoder(ReplyDecoder&&) noexcept = default;
ReplyDecoder& ReplyDecoder::operator=(ReplyDecoder&&) noexcept = default;
ReplyDecoder::~ReplyDecoder() = default;

void ReplyDecoder::feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out) {
  if (impl_->header == wire::kHeaderPaper) {
    impl_->decoder.feed(bytes, impl_->scratch);
  } else {
    impl_->swapped.assign(bytes.begin(), bytes.end());
    for (auto& b : impl_->swapped) b = impl_->swap(b);
    impl_->decoder.feed(impl_->swapped, impl_->scratch);
  }
  impl_->emit(out);
}

void ReplyDecoder::end_of_burst(std::vector<Frame>& out) {
  impl_->decoder.end_of_burst(impl_->scratch);
  impl_->emit(out);
}

void ReplyDecoder::reset() {
  const DecoderCounts now = counts();
  impl_->base = now;
  impl_->base.dropped_bytes += impl_->decoder.buffered();
  impl_->decoder.reset();
}

DecoderCounts ReplyDecoder::counts() const {
  const FrameDecoderStats& s = impl_->decoder.stats();
  DecoderCounts c = impl_->base;
  c.frames += s.frames_total();
  c.skipped_bytes += s.bytes_skipped;
  c.resyncs += s.resyncs;
  c.crc_failures += s.crc_failures;
  c.ambiguous += s.ambiguous;
  c.truncated += s.truncated;
  return c;
}

}  // namespace gyro::capture
