// live_socket.h: the daemon's --socket: the live state as JSON lines on a
// Unix socket, for `gyro-capture attach`, `nc -U` and scripts.
//
// It is built so that no neighbour can hurt the capture or another file:
//   - a path that exists is never removed unless it is a socket nobody
//     serves (lstat, S_ISSOCK, then a connect() probe); a live socket means
//     another daemon: refused, naming its pid;
//   - the socket gets an explicit mode (0660: the service's group attaches);
//   - at most max_clients clients (fewer when RLIMIT_NOFILE leaves too few
//     descriptors for the capture); the next is told so in one JSON line;
//   - accept errors (EMFILE, ENFILE, ...) re-arm the accept after a back-off;
//   - each client has its own bounded queue of whole lines; one whose queue
//     passes the cap (it stopped reading) is dropped;
//   - close() gives each client at most `linger` to take what is queued and
//     the last line, then closes them all: exit never waits on a client.
//
//   LiveSocket sock(io, {.path = "/run/gyro-capture/state.sock"}, greet, note);
//   if (auto ok = sock.open(); !ok) return fail(ok.error().message);
//   sock.publish(state_line());  // every 250 ms
//   sock.close(state_line());    // at exit
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "gyro/result.h"

namespace boost::asio {
class io_context;
}

namespace gyro::capture {

struct LiveSocketOptions {
  std::string path;                       ///< where to listen (at most 107 bytes)
  mode_t mode = 0660;                     ///< the socket file's permissions
  int max_clients = 32;                   ///< clients served at once (>= 1)
  std::size_t queue_cap = 128 * 1024;     ///< bytes waiting for one client beyond which it is dropped
  std::chrono::milliseconds linger{500};  ///< close(): the time all clients get, together
  std::size_t descriptor_reserve = 16;    ///< descriptors kept free for the capture itself
};

class LiveSocket {
 public:
  /// What a new client receives first (one line ending in '\n').
  using Greeting = std::function<std::string()>;
  /// Where events worth a log line go (refusals, drops, accept errors).
  using Note = std::function<void(std::string_view)>;

  /// Nothing happens until open(). `io` must outlive the LiveSocket and be
  /// run by one thread (the caller's).
  LiveSocket(boost::asio::io_context& io, LiveSocketOptions opt, Greeting greeting, Note note);
  ~LiveSocket();  ///< closes every client and the socket (no last line)
  LiveSocket(const LiveSocket&) = delete;
  LiveSocket& operator=(const LiveSocket&) = delete;

  /// Checks the path (see above), binds with the mode, listens and starts
  /// accepting. io_error naming the path when it is not a socket, is served
  /// by another process, or cannot be bound; then nothing was touched.
  Result<void> open();

  /// Queues `line` (ending in '\n') for every client; never blocks.
  void publish(const std::string& line);

  /// Queues `last` for every client, gives them at most opt.linger together
  /// to take their queues, closes them, stops listening and removes the
  /// socket file if it is still the one open() created. Idempotent.
  void close(const std::string& last);

  /// Clients connected now.
  [[nodiscard]] std::size_t clients() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gyro::capture
