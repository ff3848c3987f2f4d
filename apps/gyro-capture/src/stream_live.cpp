// <utility> before any Boost.Asio header: Boost 1.74 + GCC 12 in C++20 mode
// (its headers do not compile there without it).
#include "stream_live.h"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "file_publish.h"
#include "gyro/sensor_model.h"
#include "gyro_apps/command_line.h"
#include "gyro_apps/exit_code.h"
#include "port.h"
#include "run_files.h"
#include "stderr_line.h"
#include "stream_session.h"
#include "usb_adapter.h"

namespace gyro::capture {
namespace {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

struct StreamOptions {
  std::vector<std::pair<std::string, std::string>> adapter;  ///< adapter_metadata() of the port
  std::string port = "/dev/ttyUSB0";
  int baud = 115200;
  std::string out;
  std::string lock_dir = "/run/lock";
  double progress_s = 1.0;
  std::string channels = "gz";  ///< --channels, parsed into config.channels
  int stream_baud = 0;          ///< --stream-baud (0 or 115200: no switch)
  StreamConfig config;
};

Time now_time() { return std::chrono::duration_cast<Time>(Clock::now().time_since_epoch()); }
Clock::time_point to_clock(Time t) {
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(t));
}

/// The file side: FILE.partial through RateLogWriter (created exclusively,
/// fsynced every second), published as FILE when complete, never over a
/// file there (file_publish.h).
class StreamFiles : public StreamHost {
 public:
  StreamFiles(const StreamOptions& opt, std::function<void(std::span<const std::uint8_t>)> send,
              std::function<Result<void>(std::uint32_t)> set_baud)
      : opt_(opt), send_(std::move(send)), set_baud_(std::move(set_baud)) {}

  void send(std::span<const std::uint8_t> bytes) override { send_(bytes); }
  Result<void> set_baud(std::uint32_t baud) override { return set_baud_(baud); }
  Result<void> begin(const StreamStart& s) override {
    const wire::IdentityFrame& id = s.identity;
    // The link's speed while the slots came (the fast one after a switch).
    const std::uint32_t baud = s.switched_baud != 0 ? s.switched_baud : static_cast<std::uint32_t>(opt_.baud);
    std::vector<std::pair<std::string, std::string>> meta{{"port", opt_.port},
                                                          {"baud", fmt::format("{}", baud)}};
    meta.insert(meta.end(), opt_.adapter.begin(), opt_.adapter.end());
    meta.emplace_back("firmware", fmt::format("{}.{}.{}", id.fw_major, id.fw_minor, id.fw_patch));
    meta.emplace_back("fs_sel", fmt::format("{}", id.fs_sel));
    meta.emplace_back("dlpf_cfg", fmt::format("{}", id.dlpf_cfg));
    // The filter that bends the short taus of the Allan curve (gyro/stream_filter.h).
    meta.emplace_back("dlpf_bandwidth_hz", fmt::format("{}", dlpf_bandwidth_hz(id.dlpf_cfg)));
    meta.emplace_back("started_at", utc_now_iso8601());
    if (s.channels == StreamConfig{}.channels) {
      auto w =
          RateLogWriter::create(partial_path(), s.interval_us, s.lsb_per_dps, meta, CreateMode::exclusive);
      if (!w) return w.error();
      writer_.emplace(std::move(*w));
    } else {
      auto w = ImuLogWriter::create(partial_path(), s.interval_us, s.channels, ImuScale{s.lsb_per_dps}, meta,
                                    CreateMode::exclusive);
      if (!w) return w.error();
      imu_writer_.emplace(std::move(*w));
    }
    if (auto ok = flush(true); !ok) return ok;
    if (auto ok = sync_directory(std::filesystem::path(opt_.out).parent_path()); !ok) return ok;
    sync_.emplace(0, kSyncAge, SyncPolicy::Clock::now());
    return {};
  }
  Result<void> write(const RateSample& sample) override {
    if (auto ok = writer_->write(sample); !ok) return ok;
    return synced_now_and_then();
  }
  Result<void> write(const ImuSample& sample) override {
    if (auto ok = imu_writer_->write(sample); !ok) return ok;
    return synced_now_and_then();
  }
  Result<void> end(bool completed, std::string_view) override {
    if (!writer_ && !imu_writer_) return {};
    // fsync before the rename, and for a recording cut short too.
    Result<void> synced = flush(true);
    if (auto ok = writer_ ? writer_->close() : imu_writer_->close(); !ok) return ok;
    if (!synced) return synced;
    if (!completed) return {};
    return publish_no_replace(partial_path(), opt_.out);
  }
  void note(std::string_view text) override { stderr_line(text); }
  Result<void> flush(bool durable = false) {
    if (writer_) return writer_->flush(durable);
    if (imu_writer_) return imu_writer_->flush(durable);
    return {};
  }
  [[nodiscard]] std::string partial_path() const { return opt_.out + ".partial"; }

 private:
  // A power cut loses at most the slots of the last second (the rate
  // stream has many rows a second: no row limit, unlike a run log).
  static constexpr std::chrono::seconds kSyncAge{1};

  Result<void> synced_now_and_then() {
    const auto now = SyncPolicy::Clock::now();
    if (!sync_->row_written(now)) return {};
    if (auto ok = flush(true); !ok) return ok;
    sync_->synced(now);
    return {};
  }

  const StreamOptions& opt_;
  std::function<void(std::span<const std::uint8_t>)> send_;
  std::function<Result<void>(std::uint32_t)> set_baud_;
  std::optional<RateLogWriter> writer_;     // channels gz alone
  std::optional<ImuLogWriter> imu_writer_;  // any other channel set
  std::optional<SyncPolicy> sync_;
};

class LiveStream {
 public:
  LiveStream(const StreamOptions& opt, LockedPort port)
      : opt_(opt),
        port_(std::move(port)),
        serial_(io_),
        timer_(io_),
        progress_(io_),
        signals_(io_, SIGINT, SIGTERM),
        files_(
            opt_, [this](std::span<const std::uint8_t> b) { send(b); },
            [this](std::uint32_t baud) { return set_baud(baud); }),
        session_(opt_.config, files_) {
    serial_.assign(port_.release_fd());
  }

  int run() {
    signals_.async_wait([this](const boost::system::error_code& ec, int signo) {
      if (ec) return;
      session_.stop(signo == SIGINT ? "SIGINT" : "SIGTERM", now_time());
      after();
    });
    stderr_line(fmt::format("recording the {} of {} ({}) at {} baud into {}; lock {}",
                            opt_.config.imu() ? fmt::format("IMU stream ({})", opt_.config.channels.list())
                                              : std::string("rate stream"),
                            opt_.port, port_.device(), opt_.baud, opt_.out, port_.lock_path()));
    start_read();
    arm_progress();
    session_.start(now_time());
    after();
    io_.run();
    const StreamStats st = session_.stats();
    stderr_line(
        fmt::format("{} of {} slots ({:.1f} s), {} received, {} lost, {} stale, {} resyncs, {} CRC failures",
                    st.slots, st.target, static_cast<double>(st.slots) * opt_.config.interval_us * 1e-6,
                    st.received, st.lost, st.stale, st.decoder.resyncs, st.decoder.crc_failures));
    if (opt_.config.stream_baud != 0)
      stderr_line(fmt::format("{} keep-alive requests at the stream baud", st.keepalives));
    if (!session_.message().empty()) stderr_line(session_.message());
    if (port_error_) stderr_line(*port_error_);
    switch (session_.outcome()) {
      case StreamOutcome::completed:
        stderr_line(fmt::format("wrote {}", opt_.out));
        return gyro::exit_code::ok;
      case StreamOutcome::stopped:
        stderr_line(fmt::format("kept {}", files_.partial_path()));
        return gyro::exit_code::stopped;
      default:
        if (std::filesystem::exists(files_.partial_path()))
          stderr_line(fmt::format("kept {}", files_.partial_path()));
        return gyro::exit_code::failed;
    }
  }

 private:
  void send(std::span<const std::uint8_t> bytes) {
    boost::system::error_code ec;
    asio::write(serial_, asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec && !port_error_) port_error_ = fmt::format("{}: write failed: {}", opt_.port, ec.message());
  }

  Result<void> set_baud(std::uint32_t baud) {
    auto ok = set_port_baud(serial_.native_handle(), static_cast<int>(baud));
    if (ok) stderr_line(fmt::format("{}: port at {} baud", opt_.port, baud));
    return ok;
  }

  void start_read() {
    serial_.async_wait(asio::posix::descriptor_base::wait_read, [this](const boost::system::error_code& ec) {
      if (ec) {
        if (ec != asio::error::operation_aborted) failed(ec.message());
        return;
      }
      std::vector<std::uint8_t> bytes;
      const std::optional<std::string> error = read_available(serial_.native_handle(), bytes);
      if (!bytes.empty()) session_.on_bytes(bytes, now_time());
      if (error) {
        failed(*error);
        return;
      }
      after();
      if (session_.phase() != StreamPhase::finished) start_read();
    });
  }

  void failed(const std::string& what) {
    if (!port_error_) port_error_ = fmt::format("{}: the port is gone ({})", opt_.port, what);
    session_.stop("port lost", now_time());
    after();
  }

  void after() {
    if (port_error_ && session_.phase() != StreamPhase::finished) session_.stop("port error", now_time());
    if (session_.phase() == StreamPhase::finished) {
      boost::system::error_code ignored;
      timer_.cancel();
      progress_.cancel();
      signals_.cancel(ignored);
      serial_.close(ignored);
      return;
    }
    const auto deadline = session_.next_deadline();
    if (!deadline) return;
    timer_.expires_at(to_clock(*deadline));
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      session_.on_timer(now_time());
      after();
    });
  }

  void arm_progress() {
    progress_.expires_after(std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(opt_.progress_s > 0 ? opt_.progress_s : 1.0)));
    progress_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || session_.phase() == StreamPhase::finished) return;
      if (auto ok = files_.flush(); !ok) {
        port_error_ = ok.error().message;
        after();
        return;
      }
      if (opt_.progress_s > 0) {
        const StreamStats st = session_.stats();
        stderr_line(fmt::format("stream: {:.1f} of {:.1f} s ({} slots), {} lost, {} stale, {} resyncs",
                                static_cast<double>(st.slots) * opt_.config.interval_us * 1e-6,
                                opt_.config.seconds, st.slots, st.lost, st.stale, st.decoder.resyncs));
      }
      arm_progress();
    });
  }

  const StreamOptions& opt_;
  LockedPort port_;
  asio::io_context io_;
  asio::posix::stream_descriptor serial_;
  asio::steady_timer timer_;
  asio::steady_timer progress_;
  asio::signal_set signals_;
  StreamFiles files_;
  StreamSession session_;
  std::optional<std::string> port_error_;
};

/// Runs the parsed subcommand (its options checked here first).
int run_stream(StreamOptions& opt) {
  auto channels = ImuChannels::parse(opt.channels);
  if (!channels) {
    stderr_line(fmt::format("--channels: {}", channels.error().message));
    return gyro::exit_code::usage;
  }
  opt.config.channels = *channels;
  if (opt.stream_baud == static_cast<int>(wire::kBaudDefault)) opt.stream_baud = 0;  // no switch
  if (opt.stream_baud != 0) {
    if (opt.stream_baud != static_cast<int>(wire::kBaudFast)) {
      stderr_line(fmt::format("--stream-baud: must be {} (or {}: no switch), got {}", wire::kBaudFast,
                              wire::kBaudDefault, opt.stream_baud));
      return gyro::exit_code::usage;
    }
    if (opt.baud != static_cast<int>(wire::kBaudDefault)) {
      stderr_line(fmt::format(
          "--stream-baud: the switch starts from the device's {} baud, so --baud must be {} (got {})",
          wire::kBaudDefault, wire::kBaudDefault, opt.baud));
      return gyro::exit_code::usage;
    }
    opt.config.stream_baud = static_cast<std::uint32_t>(opt.stream_baud);
  }
  if (auto ok = validate(opt.config); !ok) {
    stderr_line(ok.error().message);
    return gyro::exit_code::usage;
  }
  if (opt.baud <= 0) {
    stderr_line(fmt::format("--baud: must be > 0, got {}", opt.baud));
    return gyro::exit_code::usage;
  }
  for (const std::string& p : {opt.out, opt.out + ".partial"}) {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::symlink_status(p, ec))) {  // a dangling symlink too
      stderr_line(fmt::format("{} exists already: choose another --out (nothing is overwritten)", p));
      return gyro::exit_code::failed;
    }
  }
  auto port = LockedPort::open(opt.port, opt.baud, opt.lock_dir);
  if (!port) {
    stderr_line(port.error().message);
    return gyro::exit_code::failed;
  }
  for (const std::string& note : port->notes()) stderr_line(note);
  // The stream has no reply window: the adapter is reported, never refused.
  const UsbAdapter adapter = probe_usb_adapter(port->device(), sysfs_root(), request_low_latency(port->fd()));
  stderr_line(fmt::format("adapter {}", describe(adapter)));
  opt.adapter = adapter_metadata(adapter);
  LiveStream live(opt, std::move(*port));
  return live.run();
}

}  // namespace

apps::Subcommand add_stream_command(CLI::App& parent) {
  auto state = std::make_shared<StreamOptions>();
  StreamOptions& opt = *state;
  CLI::App& app = *parent.add_subcommand(
      "stream",
      "gyro-capture stream: records the firmware's raw rate stream (GYRO_ZOUT every interval), or with "
      "--channels any channels of the sensor, from a still sensor into a CSV that `gyro-report allan` reads "
      "(docs/capture.md, docs/allan.md)");
  app.add_option("--port", opt.port, "serial port of the device (or the virtual rig's --link)")
      ->capture_default_str();
  app.add_option("--baud", opt.baud, "serial speed")->capture_default_str();
  app.add_option("--out", opt.out, "the file to write (FILE.partial until complete; never overwritten)")
      ->required();
  app.add_option("--seconds", opt.config.seconds,
                 "length of the recording, device time (warm the sensor up first)")
      ->capture_default_str();
  app.add_option("--stream-interval-us", opt.config.interval_us,
                 "time between samples, 1000..60000 us (1 ms fills 61 % of 115200 baud)")
      ->capture_default_str();
  app.add_option(
         "--channels", opt.channels,
         "channels to record, comma-separated, from gx,gy,gz,ax,ay,az,temp (one column each, in that "
         "order: deg/s, g, deg C). gz alone is the rate stream file (command S, 7 bytes a slot); any "
         "other set is an IMU stream file (command M, 19 bytes a slot: at 115200 baud 2 ms or slower, "
         "1 ms needs --stream-baud 500000)")
      ->capture_default_str();
  app.add_option(
         "--stream-baud", opt.stream_baud,
         "switch the link to 500000 baud for the stream (command B; --baud must be 115200): the device "
         "acks at 115200, both ends switch, a T every second keeps the link (the device falls back to "
         "115200 after 3 s without a command), and 115200 is restored at the end. No acknowledgement "
         "or no answer at 500000: exit 1, the port back at 115200. Default 0: no switch")
      ->capture_default_str();
  app.add_option("--lock-dir", opt.lock_dir, "directory of the port's lock file (LCK..<name>)")
      ->capture_default_str();
  app.add_option("--progress-s", opt.progress_s, "seconds between progress lines (0: none)")
      ->capture_default_str();
  return {&app, [state] { return run_stream(*state); }};
}

}  // namespace gyro::capture
