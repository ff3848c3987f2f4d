// usb_adapter_model.cpp: see usb_adapter_model.h.
#include "usb_adapter_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

namespace gyro::rig {
namespace {

// The first USB frame boundary strictly after `t_ns`.
std::int64_t frame_after(std::int64_t t_ns) { return (t_ns / kUsbFrameNs + 1) * kUsbFrameNs; }

std::size_t out_packet(AdapterKind kind) { return kind == AdapterKind::ftdi ? 64 : kCh340Packet; }

}  // namespace

Result<AdapterSpec> parse_adapter(std::string_view text) {
  const auto bad = [&] {
    return make_error(Errc::invalid_argument,
                      fmt::format("--adapter {}: expected ideal, ch340, ftdi or ftdi:LATENCY_MS (1..255)", text));
  };
  AdapterSpec s;
  if (text == "ideal") return s;
  if (text == "ch340") {
    s.kind = AdapterKind::ch340;
    return s;
  }
  if (text.substr(0, 4) != "ftdi") return bad();
  s.kind = AdapterKind::ftdi;
  if (text.size() == 4) return s;
  if (text[4] != ':') return bad();
  const std::string_view num = text.substr(5);
  int ms = 0;
  const auto [p, ec] = std::from_chars(num.data(), num.data() + num.size(), ms);
  if (num.empty() || ec != std::errc{} || p != num.data() + num.size() || ms < 1 || ms > 255) return bad();
  s.latency_ms = ms;
  return s;
}

std::string adapter_name(const AdapterSpec& spec) {
  switch (spec.kind) {
    case AdapterKind::ideal: return "ideal";
    case AdapterKind::ch340: return "ch340";
    case AdapterKind::ftdi: return fmt::format("ftdi:{}", spec.latency_ms);
  }
  return "ideal";
}

UsbAdapterModel::UsbAdapterModel(AdapterSpec spec) : spec_(spec) {}

void UsbAdapterModel::send_packet(std::size_t max_bytes) {
  const std::size_t n = std::min(max_bytes, to_pc_.size());
  for (std::size_t i = 0; i < n; ++i) {
    ready_pc_.push_back(static_cast<char>(to_pc_.front().byte));
    to_pc_.pop_front();
  }
}

void UsbAdapterModel::advance_pc(std::int64_t now_ns) {
  if (spec_.kind == AdapterKind::ftdi) {
    const std::int64_t latency = std::int64_t{spec_.latency_ms} * 1'000'000;
    if (to_pc_.empty()) {
      // Idle: the timer keeps expiring (status-only packets), keeping its phase.
      if (now_ns >= timer_start_ns_ + latency) timer_start_ns_ += (now_ns - timer_start_ns_) / latency * latency;
      return;
    }
    // What is waiting goes out when the timer expires; each expiry restarts it.
    while (!to_pc_.empty() && timer_start_ns_ + latency <= now_ns) {
      timer_start_ns_ += latency;
      send_packet(kFtdiPacketData);
    }
    if (to_pc_.empty() && now_ns >= timer_start_ns_ + latency) {
      timer_start_ns_ += (now_ns - timer_start_ns_) / latency * latency;
    }
    return;
  }
  if (spec_.kind == AdapterKind::ch340) {
    // One IN packet a frame, with what arrived before the frame began.
    while (!to_pc_.empty()) {
      const std::int64_t frame = std::max(last_frame_pc_ns_ + kUsbFrameNs, frame_after(to_pc_.front().at_ns));
      if (frame > now_ns) return;
      std::size_t n = 0;
      while (n < kCh340Packet && !to_pc_.empty() && to_pc_.front().at_ns < frame) {
        ready_pc_.push_back(static_cast<char>(to_pc_.front().byte));
        to_pc_.pop_front();
        ++n;
      }
      last_frame_pc_ns_ = frame;
    }
  }
}

void UsbAdapterModel::from_device(std::uint8_t byte, std::int64_t now_ns) {
  if (spec_.kind == AdapterKind::ideal) {
    ready_pc_.push_back(static_cast<char>(byte));
    return;
  }
  advance_pc(now_ns);
  to_pc_.push_back({byte, now_ns});
  if (spec_.kind == AdapterKind::ftdi && to_pc_.size() >= kFtdiPacketData) {
    send_packet(kFtdiPacketData);  // a full packet goes at once
    timer_start_ns_ = now_ns;
  }
}

std::string UsbAdapterModel::take_for_pc(std::int64_t now_ns) {
  advance_pc(now_ns);
  std::string out;
  out.swap(ready_pc_);
  return out;
}

std::optional<std::int64_t> UsbAdapterModel::next_for_pc() const {
  if (!ready_pc_.empty()) return std::int64_t{0};  // handed over already: due
  if (to_pc_.empty()) return std::nullopt;
  if (spec_.kind == AdapterKind::ftdi) return timer_start_ns_ + std::int64_t{spec_.latency_ms} * 1'000'000;
  return std::max(last_frame_pc_ns_ + kUsbFrameNs, frame_after(to_pc_.front().at_ns));
}

void UsbAdapterModel::from_pc(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  for (const std::uint8_t b : bytes) to_dev_.push_back({b, now_ns});
}

std::vector<std::uint8_t> UsbAdapterModel::take_for_device(std::int64_t now_ns) {
  std::vector<std::uint8_t> out;
  if (spec_.kind == AdapterKind::ideal) {
    for (const Held& h : to_dev_) out.push_back(h.byte);
    to_dev_.clear();
    return out;
  }
  // One OUT packet a frame, with what the PC wrote before the frame began.
  while (!to_dev_.empty()) {
    const std::int64_t frame = std::max(last_frame_dev_ns_ + kUsbFrameNs, frame_after(to_dev_.front().at_ns));
    if (frame > now_ns) break;
    std::size_t n = 0;
    while (n < out_packet(spec_.kind) && !to_dev_.empty() && to_dev_.front().at_ns < frame) {
      out.push_back(to_dev_.front().byte);
      to_dev_.pop_front();
      ++n;
    }
    last_frame_dev_ns_ = frame;
  }
  return out;
}

std::optional<std::int64_t> UsbAdapterModel::next_for_device() const {
  if (to_dev_.empty()) return std::nullopt;
  if (spec_.kind == AdapterKind::ideal) return to_dev_.front().at_ns;
  return std::max(last_frame_dev_ns_ + kUsbFrameNs, frame_after(to_dev_.front().at_ns));
}

std::size_t UsbAdapterModel::discard() noexcept {
  const std::size_t n = to_pc_.size() + ready_pc_.size() + to_dev_.size();
  to_pc_.clear();
  ready_pc_.clear();
  to_dev_.clear();
  return n;
}

}  // namespace gyro::rig
