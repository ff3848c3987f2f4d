// <utility> before any Boost.Asio header: Boost 1.74 + GCC 12 in C++20 mode.
#include "attach.h"

#include <fmt/format.h>
#include <unistd.h>

#include <boost/asio/buffers_iterator.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/streambuf.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "gyro/text_escape.h"
#include "gyro_apps/exit_code.h"
#include "live_view.h"
#include "tui.h"

namespace gyro::capture {

int run_attach(const char* socket_path) {
  namespace asio = boost::asio;
  // What reaches the terminal from the socket, or names it, is escaped: the
  // listener may be a neighbour's program, the path anything.
  const std::string shown_path = escape_control(socket_path);
  asio::io_context io;
  asio::local::stream_protocol::socket sock(io);
  boost::system::error_code ec;
  sock.connect(asio::local::stream_protocol::endpoint(socket_path), ec);
  if (ec) {
    std::fprintf(stderr, "gyro-capture attach: %s: %s\n", shown_path.c_str(), ec.message().c_str());
    return gyro::exit_code::failed;
  }
  const char* term = std::getenv("TERM");  // initscr() exits the process on an unknown terminal
  const bool terminal =
      term && *term && std::string_view(term) != "dumb" && ::isatty(STDIN_FILENO) && ::isatty(STDOUT_FILENO);
  std::optional<Tui> tui;
  if (terminal) tui.emplace();
  asio::streambuf buf;
  asio::steady_timer keys(io);
  std::optional<UiSnapshot> last;
  std::string error;
  bool left = false;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(10);

  std::function<void()> read_next = [&] {
    asio::async_read_until(sock, buf, '\n', [&](const boost::system::error_code& rec, std::size_t n) {
      if (rec) {
        io.stop();
        return;
      }
      // Only the newest whole line matters on the screen: a slow terminal (or
      // a loaded machine) that fell behind the daemon skips the older ones,
      // so it never lags further behind, and the keys get their turn.
      std::string_view pending(static_cast<const char*>(buf.data().data()), buf.size());
      std::size_t start = 0, end = n - 1;
      for (std::size_t next = pending.find('\n', end + 1); next != std::string_view::npos;
           next = pending.find('\n', end + 1)) {
        start = end + 1;
        end = next;
      }
      std::string text(pending.substr(start, end - start));
      buf.consume(end + 1);
      auto snap = snapshot_from_json(text);
      if (!snap) {
        error = snap.error().message;
        io.stop();
        return;
      }
      snap->title = fmt::format("attached to {}: {}", socket_path, snap->title);
      last = std::move(*snap);
      if (tui) {
        tui->draw(*last);
      } else if (std::chrono::steady_clock::now() - last_print >= std::chrono::seconds(1)) {
        last_print = std::chrono::steady_clock::now();
        std::printf(
            "run %d/%d N=%d round %d [%s]: %llu/%d readings, yaw %.4f deg, %llu timeouts, %llu stale "
            "replies, %llu resyncs\n",
            last->run_index + 1, last->runs_total, last->samples, last->round,
            escape_control(last->phase).c_str(), static_cast<unsigned long long>(last->run_readings),
            last->readings, last->last_yaw_deg, static_cast<unsigned long long>(last->timeouts),
            static_cast<unsigned long long>(last->stale_replies),
            static_cast<unsigned long long>(last->resyncs));
        std::fflush(stdout);
      }
      read_next();
    });
  };
  std::function<void()> poll_keys = [&] {
    keys.expires_after(std::chrono::milliseconds(100));
    keys.async_wait([&](const boost::system::error_code& kec) {
      if (kec) return;
      if (tui && tui->poll_key() == UiKey::quit) {
        left = true;
        boost::system::error_code ignored;
        sock.close(ignored);
        io.stop();
        return;
      }
      poll_keys();
    });
  };
  read_next();
  poll_keys();
  io.run();
  tui.reset();
  if (!error.empty()) {
    std::fprintf(stderr, "gyro-capture attach: %s: %s\n", shown_path.c_str(), escape_control(error).c_str());
    return gyro::exit_code::failed;
  }
  if (left) {
    std::fprintf(stderr, "gyro-capture attach: left %s; the daemon goes on\n", shown_path.c_str());
  } else if (last) {
    std::fprintf(stderr, "gyro-capture attach: the daemon ended (%d/%d runs complete, phase %s)\n",
                 last->runs_done, last->runs_total, escape_control(last->phase).c_str());
  } else {
    std::fprintf(stderr, "gyro-capture attach: the daemon closed the connection\n");
  }
  return gyro::exit_code::ok;
}

}  // namespace gyro::capture
