// <utility> before any Boost.Asio header: Boost 1.74 + GCC 12 in C++20 mode
// (its headers do not compile there without it).
#include "live.h"

#include <fmt/format.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/streambuf.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "capture_host.h"
#include "dir_lock.h"
#include "gyro_apps/exit_code.h"
#include "live_port.h"
#include "live_socket.h"
#include "options.h"
#include "port.h"
#include "run_files.h"
#include "stderr_line.h"
#include "tui.h"
#include "usb_adapter.h"

namespace gyro::capture {
namespace {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

Time now_time() { return std::chrono::duration_cast<Time>(Clock::now().time_since_epoch()); }
Clock::time_point to_clock(Time t) { return Clock::time_point(std::chrono::duration_cast<Clock::duration>(t)); }

std::string progress_line(const Session& s, const SessionConfig& c) {
  const SessionStats st = s.stats();
  const double interval_s = static_cast<double>(c.interval.count()) * 1e-9;
  const auto left_in_run = static_cast<double>(static_cast<std::uint64_t>(c.readings) - st.run_readings);
  return fmt::format(
      "run {}/{} N={} round {} [{}]: {}/{} readings, yaw {:.4f} deg at {:.2f} s, {} timeouts, {} stale replies, "
      "{} resyncs, {} calibrations rejected, ~{:.0f} s left in the run",
      st.run_index + 1, st.runs_total, st.samples, st.round, phase_name(s.phase()), st.run_readings, c.readings,
      st.last_yaw_deg, st.last_t_s, st.timeouts, st.stale_replies, st.decoder.resyncs,
      st.calibrations_rejected, left_in_run * interval_s);
}

class LiveCapture {
 public:
  LiveCapture(const CaptureOptions& opt, SessionConfig config, LockedPort port, RunFiles& files)
      : opt_(opt),
        config_(std::move(config)),
        port_(io_, opt.port, std::move(port)),
        timer_(io_),
        progress_(io_),
        ui_timer_(io_),
        signals_(io_, SIGINT, SIGTERM),
        stdin_(io_),
        host_(files),
        session_(config_, host_) {
    host_.on_send = [this](std::span<const std::uint8_t> bytes) { send(bytes); };
    host_.on_flush = [this] { return flush_port(); };
    host_.on_clock = [] { return now_time(); };
    host_.on_note = [this](std::string_view text) {
      if (tui_) {
        view_.note(text);
      } else {
        stderr_line(text);
      }
    };
    host_.on_prompt = [this](std::string_view text) { prompt(text); };
    host_.on_begin = [this](const RunStart& r) { view_.run_started(r.samples, r.round); };
    host_.on_reading = [this](const Reading& r) { view_.reading(r, now_time()); };
    host_.on_end = [this](bool completed) { view_.run_ended(completed); };
    title_ = fmt::format("{} -> {}", opt_.port, opt_.out);
    if (opt_.tui) tui_.emplace();
  }

  Result<std::string> open_raw(const std::string& path, bool keep_existing) {
    return port_.open_raw(path, keep_existing);
  }
  /// The port's adapter (usb_adapter.h): in the TUI's title, and named when
  /// replies came late.
  void set_adapter(const UsbAdapter& adapter) {
    adapter_ = adapter;
    if (const std::string b = brief(adapter); !b.empty()) title_ += fmt::format(" ({})", b);
  }

  int run() {
    signals_.async_wait([this](const boost::system::error_code& ec, int signo) {
      if (ec) return;
      stderr_line(fmt::format("{}: stopping; the current run keeps its .partial",
                              signo == SIGINT ? "SIGINT" : "SIGTERM"));
      session_.stop(signo == SIGINT ? "SIGINT" : "SIGTERM");
      after();
    });
    stderr_line(fmt::format("capturing from {} ({}) at {} baud into {}; lock {}", opt_.port, port_.device(),
                            opt_.baud, opt_.out, port_.lock_path()));
    if (!opt_.socket.empty()) {
      if (auto ok = open_socket(); !ok) {
        stderr_line(ok.error().message);
        return gyro::exit_code::failed;
      }
    }
    start_read();
    if (tui_) {
      arm_ui();
    } else {
      arm_progress();
    }
    session_.start(now_time());
    after();
    io_.run();
    if (tui_) {
      tui_.reset();  // give the terminal back before the summary
      for (const auto& r : view_.finished()) {
        stderr_line(fmt::format("N={} round {}: {} readings, slope {} deg/s{}", r.samples, r.round,
                                r.readings, r.slope_dps ? fmt::format("{:.5f}", *r.slope_dps) : "-",
                                r.completed ? "" : " (cut short)"));
      }
    }
    (void)port_.close_raw();
    const SessionStats st = session_.stats();
    stderr_line(fmt::format(
        "{}/{} runs complete, {} readings, {} requests, {} timeouts, {} stale replies, {} resyncs, "
        "{} CRC failures, {} invalid replies, {} stale bytes, {} skipped slots, {} runs out of "
        "step, {} calibrations rejected",
        st.runs_done, st.runs_total, st.readings, st.requests, st.timeouts, st.stale_replies,
        st.decoder.resyncs, st.decoder.crc_failures, st.invalid_replies, st.stale_bytes, st.skipped_slots,
        st.out_of_step, st.calibrations_rejected));
    if (const auto p50 = session_.schedule_error(0.5)) {
      stderr_line(
          fmt::format("schedule error |actual - planned| over {} requests: p50 {:.1f} us, p99 {:.1f} us, max "
                      "{:.1f} us",
                      st.requests, static_cast<double>(p50->count()) * 1e-3,
                      static_cast<double>(session_.schedule_error(0.99)->count()) * 1e-3,
                      static_cast<double>(session_.schedule_error(1.0)->count()) * 1e-3));
    }
    if (!session_.message().empty()) stderr_line(session_.message());
    if (auto hint = late_replies_hint(adapter_, {st.requests, st.timeouts, st.stale_replies, st.out_of_step, st.stale_bytes})) {
      stderr_line(*hint);
    }
    if (port_error_) {
      stderr_line(*port_error_);
      return gyro::exit_code::failed;
    }
    switch (session_.outcome()) {
      case Outcome::completed: return gyro::exit_code::ok;
      case Outcome::stopped: return gyro::exit_code::stopped;
      default: return gyro::exit_code::failed;
    }
  }

 private:
  void send(std::span<const std::uint8_t> bytes) {
    if (auto error = port_.send(bytes); error && !port_error_) port_error_ = std::move(error);
  }

  // The port is read here only, synchronously, when the reactor says it is
  // readable (wait_readable) and before every timer is handed to the session
  // (drain()). So no byte ever waits in a completion handler the session
  // has not seen: a reply that reached the port before its window's timer
  // fired is taken, and a flush (flush_port) sees everything that came
  // before the request it precedes.
  void start_read() {
    port_.wait_readable([this](std::optional<std::string> error) {
      if (error) {
        port_failed(*error);
        return;
      }
      if (!drain()) return;
      after();
      if (session_.phase() != Phase::finished) start_read();
    });
  }

  // Hands what the port holds to the session (recorded for --raw-out: a
  // failed recording stops the campaign). False when the port failed.
  bool drain() {
    if (!port_.is_open() || session_.phase() == Phase::finished) return true;
    LivePort::Read r = port_.read_now();
    if (r.raw_error && !port_error_) {
      port_error_ = std::move(r.raw_error);
      session_.stop("--raw-out failed");
    }
    if (!r.bytes.empty() && session_.phase() != Phase::finished) session_.on_bytes(r.bytes, now_time());
    if (r.port_error) {
      port_failed(*r.port_error);
      return false;
    }
    return true;
  }

  // SessionHost::flush_input: what the port holds now is stale (it came
  // before the request about to be sent). Called from inside the session: a
  // failed recording stops it at after(), a failed port at the next read.
  std::size_t flush_port() {
    std::optional<std::string> raw_error;
    const std::size_t n = port_.flush_stale(raw_error);
    if (raw_error && !port_error_) port_error_ = std::move(raw_error);
    return n;
  }

  void port_failed(const std::string& what) {
    if (session_.phase() == Phase::finished || !port_.is_open()) {
      after();
      return;
    }
    const std::string why = fmt::format("{}: the port is gone ({})", opt_.port, what);
    if (opt_.reconnect_s > 0) {
      stderr_line(fmt::format("{}; reconnecting for up to {} s", why, opt_.reconnect_s));
      port_.drop();
      session_.link_lost("port lost");
      port_.reopen(
          opt_.reconnect_s, opt_.baud, opt_.lock_dir,
          [this](double gone_s) {
            if (session_.phase() == Phase::finished) return;
            stderr_line(
                fmt::format("reconnected to {} ({}) after {:.1f} s", opt_.port, port_.device(), gone_s));
            start_read();
            session_.link_restored(now_time());
            after();
          },
          [this](std::string message) {
            if (session_.phase() == Phase::finished) return;
            port_error_ = std::move(message);
            session_.stop("port lost");
            after();
          });
      after();
      return;
    }
    port_error_ = why;
    session_.stop("port lost");
    after();
  }

  // After every call into the session: re-arm the timer, or wind down.
  void after() {
    if (port_error_ && session_.phase() != Phase::finished) session_.stop("port error");
    if (session_.phase() == Phase::finished) {
      shutdown();
      return;
    }
    const auto deadline = session_.next_deadline();
    if (!deadline) {
      if (armed_) timer_.cancel();
      armed_ = false;
      return;
    }
    if (armed_ && *deadline == armed_at_) return;
    armed_ = true;
    armed_at_ = *deadline;
    const std::uint64_t gen = ++generation_;
    timer_.expires_at(to_clock(*deadline));
    timer_.async_wait([this, gen](const boost::system::error_code& ec) {
      if (ec || gen != generation_) return;
      armed_ = false;
      // Bytes that reached the port before this wake-up belong to the time
      // before it (a reply at the end of its window, not a timeout).
      if (!drain()) return;
      if (session_.phase() == Phase::finished) {
        after();
        return;
      }
      session_.on_timer(now_time());
      after();
    });
  }

  void arm_progress() {
    if (opt_.progress_s <= 0) return;
    progress_.expires_after(std::chrono::milliseconds(static_cast<long>(opt_.progress_s * 1000)));
    progress_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || session_.phase() == Phase::finished) return;
      stderr_line(progress_line(session_, config_));
      arm_progress();
    });
  }

  void arm_ui() {
    ui_timer_.expires_after(std::chrono::milliseconds(100));
    ui_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || !tui_ || session_.phase() == Phase::finished) return;
      for (UiKey k; (k = tui_->poll_key()) != UiKey::none;) {
        if (k == UiKey::quit) {
          session_.stop("q pressed");
          after();
          return;
        }
        if (k == UiKey::pause) {
          session_.set_paused(!session_.paused());
          view_.note(session_.paused() ? "paused (p resumes)" : "resumed");
        }
        if (k == UiKey::confirm && session_.phase() == Phase::prompting) {
          session_.confirm(now_time());
          after();
        }
      }
      draw();
      arm_ui();
    });
  }

  void draw() { tui_->draw(make_snapshot(session_, config_, view_, now_time(), title_)); }

  // --- the daemon's socket (live_socket.h): the state every 250 ms.
  Result<void> open_socket() {
    LiveSocketOptions o;
    o.path = opt_.socket;
    o.mode = static_cast<mode_t>(parse_mode(opt_.socket_mode).value_or(0660));  // checked by the parser
    o.max_clients = opt_.max_clients;
    socket_.emplace(
        io_, std::move(o), [this] { return state_line(); },
        [this](std::string_view text) {
          if (tui_) {
            view_.note(text);
          } else {
            stderr_line(text);
          }
        });
    if (auto ok = socket_->open(); !ok) {
      socket_.reset();
      return ok;
    }
    stderr_line(fmt::format("publishing the live state as JSON lines on {} (mode {:04o}, at most {} clients)",
                            opt_.socket, parse_mode(opt_.socket_mode).value_or(0660), opt_.max_clients));
    arm_publish();
    return {};
  }

  std::string state_line() { return to_json(make_snapshot(session_, config_, view_, now_time(), title_)) + "\n"; }

  void arm_publish() {
    publish_timer_.expires_after(std::chrono::milliseconds(250));
    publish_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || session_.phase() == Phase::finished || !socket_) return;
      if (socket_->clients() > 0) socket_->publish(state_line());
      arm_publish();
    });
  }

  // The last state (finished) to every client that takes it within the
  // linger (at most 0.5 s in all), then everyone is closed.
  void close_socket() {
    if (socket_) socket_->close(state_line());
  }

  void prompt(std::string_view text) {
    if (tui_) {
      view_.note(text);
      if (opt_.no_prompt) {
        asio::post(io_, [this] {
          session_.confirm(now_time());
          after();
        });
      } else {
        view_.note("press Enter when ready");
      }
      return;
    }
    stderr_line(text);
    if (opt_.no_prompt) {
      stderr_line("--no-prompt: taken as confirmed");
      asio::post(io_, [this] {
        session_.confirm(now_time());
        after();
      });
      return;
    }
    stderr_line("press Enter when ready");
    if (!stdin_.is_open()) {
      const int fd = ::dup(STDIN_FILENO);
      if (fd < 0) {
        session_.stop("no operator: cannot read stdin");
        after();
        return;
      }
      stdin_.assign(fd);
    }
    asio::async_read_until(stdin_, stdin_buf_, '\n', [this](const boost::system::error_code& ec, std::size_t n) {
      if (ec) {
        if (ec == asio::error::operation_aborted) return;
        session_.stop("no operator: stdin closed at the prompt");
        after();
        return;
      }
      stdin_buf_.consume(n);
      session_.confirm(now_time());
      after();
    });
  }

  void shutdown() {
    if (down_) return;
    down_ = true;
    boost::system::error_code ec;
    timer_.cancel();
    progress_.cancel();
    ui_timer_.cancel();
    publish_timer_.cancel();
    close_socket();
    signals_.cancel(ec);
    port_.cancel();
    if (stdin_.is_open()) stdin_.cancel(ec);
    io_.stop();
  }

  const CaptureOptions& opt_;
  SessionConfig config_;
  asio::io_context io_;
  LivePort port_;  // after io_: it is built on it
  asio::steady_timer timer_;
  asio::steady_timer progress_;
  asio::steady_timer ui_timer_;
  LiveView view_;
  std::string title_;
  asio::steady_timer publish_timer_{io_};
  std::optional<LiveSocket> socket_;
  std::optional<Tui> tui_;
  asio::signal_set signals_;
  asio::posix::stream_descriptor stdin_;
  asio::streambuf stdin_buf_;
  CaptureHost host_;
  Session session_;
  std::optional<std::string> port_error_;
  UsbAdapter adapter_;
  bool armed_ = false;
  Time armed_at_{};
  std::uint64_t generation_ = 0;
  bool down_ = false;
};

}  // namespace

int run_live(const CaptureOptions& opt, SessionConfig config) {
  // One campaign per output directory, whatever its port, held until the
  // end (dir_lock.h).
  if (auto ok = prepare_out_dir(opt.out); !ok) {
    stderr_line(ok.error().message);
    return gyro::exit_code::failed;
  }
  auto out_lock = DirLock::acquire(opt.out, "gyro-capture");
  if (!out_lock) {
    stderr_line(out_lock.error().message);
    return gyro::exit_code::failed;
  }
  if (!out_lock->taken_over().empty()) {
    stderr_line(fmt::format("{}: took over a stale lock (\"{}\": that process is gone)",
                            out_lock->path().string(), out_lock->taken_over()));
  }
  auto planned = plan_runs(opt.out, campaign_runs(config), opt.resume);
  if (!planned) {
    stderr_line(planned.error().message);
    return gyro::exit_code::failed;
  }
  if (planned->empty()) {
    stderr_line(fmt::format("every run of the campaign is in {} already", opt.out));
    return gyro::exit_code::ok;
  }
  config.runs = *planned;
  config.flush_before_request = true;
  auto port = LockedPort::open(opt.port, opt.baud, opt.lock_dir);
  if (!port) {
    stderr_line(port.error().message);
    return gyro::exit_code::failed;
  }
  for (const std::string& note : port->notes()) stderr_line(note);
  // The USB adapter: ask for low latency, and stop before the first run
  // when its latency timer would still make replies miss their window.
  const UsbAdapter adapter = probe_usb_adapter(port->device(), sysfs_root(), request_low_latency(port->fd()));
  stderr_line(fmt::format("adapter {}", describe(adapter)));
  if (auto problem = latency_problem(adapter, config.reply_timeout, config.interval)) {
    stderr_line(*problem);
    return gyro::exit_code::failed;
  }
  std::vector<std::pair<std::string, std::string>> meta{{"port", opt.port}, {"baud", fmt::format("{}", opt.baud)}};
  for (auto& kv : adapter_metadata(adapter)) meta.push_back(std::move(kv));
  RunFiles files(opt.out, std::move(meta));
  auto capture = std::make_unique<LiveCapture>(opt, std::move(config), std::move(*port), files);
  capture->set_adapter(adapter);
  if (!opt.raw_out.empty()) {
    auto ok = capture->open_raw(opt.raw_out, opt.resume);
    if (!ok) {
      stderr_line(ok.error().message);
      return gyro::exit_code::failed;
    }
    if (*ok != opt.raw_out)
      stderr_line(fmt::format("--resume: {} is kept; recording into {}", opt.raw_out, *ok));
  }
  return capture->run();
}

}  // namespace gyro::capture
