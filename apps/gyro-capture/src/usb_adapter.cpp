#include "usb_adapter.h"

#include <fmt/format.h>
#include <linux/serial.h>
#include <sys/ioctl.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace gyro::capture {
namespace {

namespace fs = std::filesystem;

// The first line of a small sysfs file, trimmed; nullopt when unreadable.
std::optional<std::string> read_line(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  std::string s;
  std::getline(in, s);
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

template <typename T>
std::optional<T> parse_number(const std::optional<std::string>& text, int base) {
  if (!text || text->empty()) return std::nullopt;
  T v{};
  const char* end = text->data() + text->size();
  const auto [p, ec] = std::from_chars(text->data(), end, v, base);
  if (ec != std::errc{} || p != end) return std::nullopt;
  return v;
}

struct KnownChip {
  std::uint16_t vendor, product;
  const char* name;
};

// USB ids of the adapters found on Arduino boards and their clones.
constexpr KnownChip kChips[] = {
    {0x1a86, 0x7523, "CH340"},  {0x1a86, 0x5523, "CH341"},  {0x1a86, 0x55d4, "CH9102"},
    {0x0403, 0x6001, "FT232R"}, {0x0403, 0x6015, "FT231X"}, {0x0403, 0x6014, "FT232H"},
    {0x0403, 0x6010, "FT2232"}, {0x10c4, 0xea60, "CP210x"}, {0x10c4, 0xea70, "CP2105"},
};

std::string chip_name(std::optional<std::uint16_t> vendor, std::optional<std::uint16_t> product,
                      const std::string& driver, const std::string& tty) {
  if (vendor && product) {
    for (const KnownChip& c : kChips) {
      if (c.vendor == *vendor && c.product == *product) return c.name;
    }
  }
  if (driver == "cdc_acm" || tty.rfind("ttyACM", 0) == 0) return "USB CDC ACM";
  if (driver == "ftdi_sio") return "FTDI";
  if (driver == "ch341") return "CH340";
  if (driver == "cp210x") return "CP210x";
  return vendor ? "USB serial" : "";
}

}  // namespace

std::string sysfs_root() {
  const char* env = std::getenv("GYRO_CAPTURE_SYSFS_ROOT");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("/sys");
}

bool request_low_latency(int fd) {
  serial_struct ss{};
  if (::ioctl(fd, TIOCGSERIAL, &ss) != 0) return false;
  constexpr int kLowLatency = static_cast<int>(ASYNC_LOW_LATENCY);
  if ((ss.flags & kLowLatency) != 0) return true;
  ss.flags |= kLowLatency;
  return ::ioctl(fd, TIOCSSERIAL, &ss) == 0;
}

UsbAdapter probe_usb_adapter(const std::string& device, const std::string& sysfs, bool low_latency) {
  UsbAdapter a;
  a.low_latency = low_latency;
  a.tty = fs::path(device).filename().string();
  const fs::path root(sysfs);
  const fs::path dev = root / "class" / "tty" / a.tty / "device";
  std::error_code ec;
  if (!fs::exists(dev, ec)) return a;
  // ftdi_sio puts latency_timer on the usb-serial port device itself.
  if (auto ms = parse_number<int>(read_line(dev / "latency_timer"), 10)) {
    a.latency_timer_ms = *ms;
    a.latency_timer_path = (dev / "latency_timer").string();
  }
  // The driver of the port (usb-serial) or of the interface (cdc_acm).
  const fs::path canon = fs::canonical(dev, ec);
  if (ec) return a;
  const fs::path canon_root = fs::weakly_canonical(root, ec);
  for (fs::path p = canon; !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (a.driver.empty() && fs::is_symlink(p / "driver", ec)) {
      a.driver = fs::read_symlink(p / "driver", ec).filename().string();
    }
    const auto vendor = parse_number<std::uint16_t>(read_line(p / "idVendor"), 16);
    const auto product = parse_number<std::uint16_t>(read_line(p / "idProduct"), 16);
    if (vendor && product) {
      a.vendor = vendor;
      a.product = product;
      break;
    }
    if (p == canon_root) break;
  }
  a.chip = chip_name(a.vendor, a.product, a.driver, a.tty);
  return a;
}

std::string describe(const UsbAdapter& a) {
  if (a.chip.empty()) {
    return fmt::format("{}: no USB adapter known to sysfs (a pty or an on-board UART){}", a.tty,
                       a.low_latency ? ", low latency set" : "");
  }
  std::string text = a.chip;
  if (a.vendor && a.product) {
    text +=
        fmt::format(" ({:04x}:{:04x}{}{})", *a.vendor, *a.product, a.driver.empty() ? "" : ", ", a.driver);
  }
  if (a.latency_timer_ms) {
    text += fmt::format(", latency timer {} ms", *a.latency_timer_ms);
  } else {
    text += ", no latency timer (delivers per USB frame, ~1 ms)";
  }
  text += a.low_latency ? ", low latency set" : ", low latency not available";
  return fmt::format("{}: {}", a.tty, text);
}

std::string brief(const UsbAdapter& a) {
  if (a.chip.empty()) return {};
  return a.latency_timer_ms ? fmt::format("{} {} ms", a.chip, *a.latency_timer_ms) : a.chip;
}

std::vector<std::pair<std::string, std::string>> adapter_metadata(const UsbAdapter& a) {
  std::vector<std::pair<std::string, std::string>> m;
  m.emplace_back("adapter", a.chip.empty() ? "none" : a.chip);
  if (a.vendor && a.product) m.emplace_back("usb_id", fmt::format("{:04x}:{:04x}", *a.vendor, *a.product));
  if (a.latency_timer_ms) m.emplace_back("latency_timer_ms", fmt::format("{}", *a.latency_timer_ms));
  return m;
}

std::optional<std::string> latency_problem(const UsbAdapter& a, Duration reply_timeout, Duration interval) {
  if (!a.latency_timer_ms) return std::nullopt;
  const int latency = *a.latency_timer_ms;
  // A short reply waits up to the timer, then up to a USB frame (1 ms).
  const Duration late = std::chrono::milliseconds(latency + 1);
  if (late <= reply_timeout) return std::nullopt;
  const double window_ms = std::chrono::duration<double, std::milli>(reply_timeout).count();
  const double interval_ms = std::chrono::duration<double, std::milli>(interval).count();
  std::string vid = a.vendor ? fmt::format("{:04x}", *a.vendor) : "0403";
  std::string pid = a.product ? fmt::format("{:04x}", *a.product) : "6001";
  std::string text = fmt::format(
      "{}: the {} holds a short reply up to its latency timer, {} ms, longer than the {:g} ms reply window "
      "(--reply-timeout-ms): most replies would arrive after their window{}. Fix it before the campaign: "
      "lower the timer now (as root: echo 1 > {}), and for good with a udev rule, e.g. "
      "/etc/udev/rules.d/99-gyro-latency.rules: ACTION==\"add\", SUBSYSTEM==\"tty\", "
      "ATTRS{{idVendor}}==\"{}\", "
      "ATTRS{{idProduct}}==\"{}\", ATTR{{device/latency_timer}}=\"1\" (then unplug and replug the board)",
      a.tty, a.chip, latency, window_ms, a.low_latency ? "" : " (the driver did not take low latency)",
      a.latency_timer_path.empty() ? "/sys/class/tty/" + a.tty + "/device/latency_timer"
                                   : a.latency_timer_path,
      vid, pid);
  const double wide_ms = latency + 1.0;
  if (std::chrono::milliseconds(latency + 1) <= interval) {
    text += fmt::format(
        "; or widen the window, --reply-timeout-ms {:g}: that costs every reading up to {} ms of PC-time "
        "jitter (t_s is when the request went out; t_dev_s is unaffected) and leaves a late reply {:g} ms "
        "before the next request",
        wide_ms, latency, interval_ms - wide_ms);
  } else {
    text += fmt::format(
        "; a window that wide ({:g} ms) does not fit the {:g} ms interval: it would take --interval-ms {:g} "
        "--reply-timeout-ms {:g}, fewer readings per second than the paper's protocol",
        wide_ms, interval_ms, wide_ms + 2, wide_ms);
  }
  return text;
}

std::optional<std::string> late_replies_hint(const UsbAdapter& a, const LateReplies& seen) {
  // A late paper reply mostly lands between two windows and is flushed
  // before the next request: count those bytes as 3-byte frames too.
  const bool many_late =
      seen.requests >= 20 && (seen.stale_replies + seen.stale_bytes / 3) * 10 >= seen.requests;
  if (seen.out_of_step == 0 && !many_late) return std::nullopt;
  return fmt::format(
      "replies came after their window: {} of {} requests timed out, {} replies arrived late{}. The link "
      "holds them back: {}. A USB adapter does this when it keeps short replies for a latency timer longer "
      "than the window (an FTDI chip at its default 16 ms): lower the timer to 1 ms (a udev rule "
      "ATTR{{device/latency_timer}}=\"1\", docs/capture.md \"USB adapters\") or widen --reply-timeout-ms "
      "(and "
      "--interval-ms) past it; an overloaded PC or device does it too",
      seen.timeouts, seen.requests, seen.stale_replies,
      seen.out_of_step > 0 ? fmt::format(", {} runs cut because the replies stayed behind", seen.out_of_step)
                           : "",
      describe(a));
}

}  // namespace gyro::capture
