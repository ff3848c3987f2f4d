// usb_adapter.h: which USB-serial adapter is behind a tty, and how late it
// delivers short replies.
//
// A Nano's serial port is a USB chip: a CH340 on clones, an FTDI FT232R on
// genuine boards. An FTDI chip holds a short reply until 62 bytes wait or
// its latency timer expires (16 ms by default on Linux), longer than the
// paper's 10 ms reply window. This module looks the adapter up in sysfs
// (/sys/class/tty/<tty>/device, walked up to the USB device's idVendor and
// idProduct), asks the driver for low latency (TIOCSSERIAL with
// ASYNC_LOW_LATENCY, as `setserial low_latency` does: ftdi_sio then sets its
// timer to 1 ms; harmless where unsupported, e.g. a pty), reads the latency
// timer back, and says what to do when it is still longer than the window.
//
//   const bool asked = request_low_latency(fd);
//   const UsbAdapter a = probe_usb_adapter("/dev/ttyUSB0", sysfs_root(), asked);
//   if (auto warning = latency_problem(a, config.reply_timeout, config.interval)) ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "schedule.h"

namespace gyro::capture {

/// What sysfs says about the adapter behind a tty.
struct UsbAdapter {
  std::string tty;  ///< the tty's name in /sys/class/tty ("ttyUSB0")
  /// The chip ("FT232R", "CH340", "CP210x", "USB CDC ACM", "USB serial"
  /// for an unknown USB chip); empty when the tty is no USB device (a pty,
  /// an on-board UART) or sysfs does not know it.
  std::string chip;
  std::optional<std::uint16_t> vendor;   ///< USB idVendor
  std::optional<std::uint16_t> product;  ///< USB idProduct
  std::string driver;                    ///< the kernel driver's name ("ftdi_sio"), if sysfs names it
  /// The latency timer, ms, read from device/latency_timer after the
  /// low-latency request; nullopt when the chip has none (CH340, CP210x,
  /// CDC ACM deliver within about a USB frame) or sysfs has no such file.
  std::optional<int> latency_timer_ms;
  std::string latency_timer_path;  ///< where latency_timer_ms was read ("" when none)
  bool low_latency = false;        ///< the driver took ASYNC_LOW_LATENCY
};

/// The sysfs root to use: $GYRO_CAPTURE_SYSFS_ROOT when set and not empty
/// (for tests: a fake tree), else "/sys".
std::string sysfs_root();

/// Asks the driver of the open tty `fd` for low latency (TIOCGSERIAL, set
/// ASYNC_LOW_LATENCY, TIOCSSERIAL). True when the driver took it; false
/// (and nothing changed) where the tty has no serial_struct (a pty) or the
/// driver refused. Never fails otherwise.
bool request_low_latency(int fd);

/// Looks up the adapter behind `device` (the resolved path, "/dev/ttyUSB0")
/// under `sysfs` (normally "/sys"): the tty's name is the path's last part.
/// `low_latency` is what request_low_latency() returned (recorded only).
/// Missing files leave the fields empty; it never fails.
UsbAdapter probe_usb_adapter(const std::string& device, const std::string& sysfs, bool low_latency);

/// One line for the operator and the TUI: "FT232R (0403:6001, ftdi_sio),
/// latency timer 16 ms, low latency not available", "no USB adapter (pty or
/// on-board UART)".
std::string describe(const UsbAdapter& adapter);

/// A few words for a title line: "FT232R 16 ms", "CH340"; empty when the
/// tty is no USB adapter (nothing worth the space).
std::string brief(const UsbAdapter& adapter);

/// The log metadata keys: adapter, usb_id, latency_timer_ms (the ones known).
std::vector<std::pair<std::string, std::string>> adapter_metadata(const UsbAdapter& adapter);

/// When the adapter's latency timer (plus a 1 ms USB frame) is longer than
/// the reply window `reply_timeout`, the message that says so and how to fix
/// it (the udev rule, writing the timer now, or a wider --reply-timeout-ms
/// within `interval` and what that costs); nullopt when it fits.
std::optional<std::string> latency_problem(const UsbAdapter& adapter, Duration reply_timeout,
                                           Duration interval);

/// What a campaign saw of late replies (SessionStats' counters).
struct LateReplies {
  std::uint64_t requests = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t stale_replies = 0;  ///< replies that came after their window
  std::uint64_t out_of_step = 0;    ///< runs cut because the replies stayed behind
  std::uint64_t stale_bytes = 0;    ///< bytes flushed before a request (replies that came between windows)
};

/// After a campaign: when replies came late often enough to blame the link
/// (a run cut out of step, or at least 20 requests of which a tenth or more
/// got a late reply, counting the flushed bytes as paper frames of 3 bytes), the message naming the adapter
/// (`adapter`, as sysfs knew it) and the fixes; nullopt otherwise. For adapters sysfs cannot name (the
/// latency_problem() check before the first run needs a timer).
std::optional<std::string> late_replies_hint(const UsbAdapter& adapter, const LateReplies& seen);

}  // namespace gyro::capture
