// usb_adapter_model.h: when a USB-serial adapter hands the device's bytes to
// the PC, and the PC's to the device -- the timing of the chip between the
// AVR's UART and the pty, for gyro-rig --adapter: `ideal`, `ftdi:L` (an
// FT232R, latency timer L ms) or `ch340`. Pure logic, on the caller's clock.
// The models and where their numbers come from: docs/rig.md, "USB adapters".
//
//   UsbAdapterModel a(*parse_adapter("ftdi:16"));
//   a.from_device(0xA5, now_ns);                 // the UART received a byte
//   std::string out = a.take_for_pc(now_ns);     // what the PC may read now
//   if (auto t = a.next_for_pc()) sleep_until(*t);
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"

namespace gyro::rig {

/// Which chip.
enum class AdapterKind { ideal, ftdi, ch340 };

/// An adapter and its setting.
struct AdapterSpec {
  AdapterKind kind = AdapterKind::ideal;
  int latency_ms = 16;  ///< ftdi only: the latency timer, 1..255 ms
};

/// Parses "ideal", "ch340", "ftdi" (16 ms) or "ftdi:L" (L in 1..255);
/// invalid_argument saying what is accepted otherwise.
Result<AdapterSpec> parse_adapter(std::string_view text);

/// The spec as parse_adapter() reads it ("ftdi:16", "ch340", "ideal").
std::string adapter_name(const AdapterSpec& spec);

/// Data bytes per device-to-PC USB packet: FTDI 62 (64 less 2 status
/// bytes), CH340 32.
inline constexpr std::size_t kFtdiPacketData = 62;
inline constexpr std::size_t kCh340Packet = 32;
inline constexpr std::int64_t kUsbFrameNs = 1'000'000;  ///< full-speed USB frame

/// The chip's two directions. The caller passes the clock: `now_ns` on any
/// monotonic timeline starting at 0 (USB frames fall on its whole
/// milliseconds), non-decreasing from call to call.
class UsbAdapterModel {
 public:
  explicit UsbAdapterModel(AdapterSpec spec = {});

  [[nodiscard]] const AdapterSpec& spec() const noexcept { return spec_; }

  /// Device -> PC: the chip's UART received `byte` at `now_ns`.
  void from_device(std::uint8_t byte, std::int64_t now_ns);
  /// The bytes the PC has been handed by `now_ns` and not taken yet, in order.
  std::string take_for_pc(std::int64_t now_ns);
  /// When the next held byte goes to the PC (the caller's wake-up; 0 when
  /// bytes are ready to take now); nullopt when the chip holds none.
  [[nodiscard]] std::optional<std::int64_t> next_for_pc() const;
  /// Bytes the chip holds for the PC.
  [[nodiscard]] std::size_t held_for_pc() const noexcept { return to_pc_.size(); }

  /// PC -> device: the PC wrote `bytes` at `now_ns`.
  void from_pc(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  /// The bytes the chip's UART has by `now_ns`, in order.
  std::vector<std::uint8_t> take_for_device(std::int64_t now_ns);
  /// When the next held PC byte reaches the device side; nullopt when none.
  [[nodiscard]] std::optional<std::int64_t> next_for_device() const;
  /// Bytes the chip holds for the device.
  [[nodiscard]] std::size_t held_for_device() const noexcept { return to_dev_.size(); }

  /// Drops everything held (the USB cable was pulled); returns how many bytes.
  std::size_t discard() noexcept;

 private:
  struct Held {
    std::uint8_t byte;
    std::int64_t at_ns;  ///< when the chip got it
  };
  void advance_pc(std::int64_t now_ns);
  void send_packet(std::size_t max_bytes);

  AdapterSpec spec_;
  std::deque<Held> to_pc_;
  std::string ready_pc_;                  ///< handed to the PC, not taken yet
  std::int64_t timer_start_ns_ = 0;       ///< ftdi: the latency timer's last restart
  std::int64_t last_frame_pc_ns_ = -kUsbFrameNs;   ///< ch340: the last IN frame used
  std::deque<Held> to_dev_;
  std::int64_t last_frame_dev_ns_ = -kUsbFrameNs;  ///< the last OUT frame used
};

}  // namespace gyro::rig
