// <utility> before any Boost.Asio header: Boost 1.74 + GCC 12 in C++20 mode
// (its headers do not compile there without it).
// clang-format off
#include <utility>
// clang-format on
#include "live_socket.h"

#include <dirent.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <list>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace gyro::capture {
namespace {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using Socket = asio::local::stream_protocol::socket;

std::string errno_text(int e) { return std::strerror(e); }

std::string kind_of(mode_t m) {
  if (S_ISREG(m)) return "a regular file";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return "not a socket";
}

// "pid 1234 (gyro-capture)", from the listener's credentials (SO_PEERCRED
// holds them from its listen()).
std::string peer_name(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0 || cred.pid <= 0) return "another process";
  std::string comm;
  std::ifstream in(fmt::format("/proc/{}/comm", cred.pid));
  std::getline(in, comm);
  return comm.empty() ? fmt::format("pid {}", cred.pid) : fmt::format("pid {} ({})", cred.pid, comm);
}

// Descriptors open in this process now (/proc/self/fd; 0 when unknown).
std::size_t descriptors_in_use() {
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return 0;
  std::size_t n = 0;
  while (const dirent* e = ::readdir(dir)) {
    if (e->d_name[0] != '.') ++n;
  }
  ::closedir(dir);
  return n > 0 ? n - 1 : 0;  // not the directory's own descriptor
}

// Sends what it can without blocking; the bytes sent, or -1 (errno set) on
// an error other than "would block".
ssize_t send_some(int fd, const char* data, std::size_t size) {
  for (;;) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n >= 0) return n;
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    return -1;
  }
}

}  // namespace

struct LiveSocket::Impl {
  struct Client {
    explicit Client(Socket s) : sock(std::move(s)) {}
    Socket sock;
    std::deque<std::shared_ptr<const std::string>> queue;  // whole lines; the front may be partly sent
    std::size_t sent = 0;                                  // bytes of queue.front() sent
    std::size_t waiting = 0;                               // bytes queued, not sent
    bool writing = false;                                  // a wait for writability is armed
    bool gone = false;
    std::array<char, 256> scratch{};
  };
  using ClientPtr = std::shared_ptr<Client>;

  Impl(asio::io_context& io_, LiveSocketOptions o, Greeting g, Note n)
      : io(io_), opt(std::move(o)), greeting(std::move(g)), note(std::move(n)), retry(io_) {}

  asio::io_context& io;
  LiveSocketOptions opt;
  Greeting greeting;
  Note note;
  std::optional<asio::local::stream_protocol::acceptor> acceptor;
  asio::steady_timer retry;
  std::chrono::milliseconds backoff{0};
  std::list<ClientPtr> clients;
  std::size_t budget = 0;  // max_clients, lowered to what RLIMIT_NOFILE allows
  dev_t dev = 0;
  ino_t ino = 0;
  bool closed = false;
  Clock::time_point last_refusal_note{};
  std::size_t refusals_unsaid = 0;

  Result<void> check_path() {
    auto fail = [this](std::string why) {
      return make_error(Errc::io_error, fmt::format("--socket {}: {}", opt.path, why));
    };
    if (opt.path.empty() || opt.path.size() >= sizeof(sockaddr_un{}.sun_path)) {
      return fail(fmt::format("a Unix socket path must have 1 to {} bytes; choose a shorter one",
                              sizeof(sockaddr_un{}.sun_path) - 1));
    }
    struct stat st {};
    if (::lstat(opt.path.c_str(), &st) != 0) {
      if (errno == ENOENT) return {};
      return fail(fmt::format("cannot check it: {}", errno_text(errno)));
    }
    if (!S_ISSOCK(st.st_mode)) {
      return fail(
          fmt::format("exists and is {}, not a socket; left untouched: choose another path or remove it "
                      "yourself",
                      kind_of(st.st_mode)));
    }
    // A socket: does anyone serve it?
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return fail(fmt::format("cannot probe it: {}", errno_text(errno)));
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, opt.path.c_str(), opt.path.size() + 1);
    const int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    const int e = errno;
    if (rc == 0) {
      const std::string who = peer_name(fd);
      ::close(fd);
      return fail(
          fmt::format("served by {}: another daemon is publishing here; stop it or choose another "
                      "--socket path",
                      who));
    }
    ::close(fd);
    if (e == ENOENT) return {};  // gone meanwhile
    if (e == EAGAIN)
      return fail("served by another process (its queue of connections is full); left untouched");
    if (e != ECONNREFUSED)
      return fail(fmt::format("cannot tell whether it is in use ({}); left untouched", errno_text(e)));
    if (::unlink(opt.path.c_str()) != 0 && errno != ENOENT) {
      return fail(fmt::format("cannot remove the stale socket: {}", errno_text(errno)));
    }
    note(fmt::format("--socket {}: replaced a stale socket nobody listened on", opt.path));
    return {};
  }

  Result<void> listen() {
    auto fail = [this](const std::string& why) {
      return make_error(Errc::io_error, fmt::format("--socket {}: cannot listen: {}", opt.path, why));
    };
    boost::system::error_code ec;
    acceptor.emplace(io);
    acceptor->open(asio::local::stream_protocol(), ec);
    if (ec) return fail(ec.message());
    // bind() creates the file with 0777 & ~umask: the umask makes it exactly
    // opt.mode, with no moment where it is wider.
    const mode_t old = ::umask(static_cast<mode_t>(~opt.mode & 0777));
    acceptor->bind(asio::local::stream_protocol::endpoint(opt.path), ec);
    ::umask(old);
    if (ec) {
      acceptor.reset();
      return fail(ec == asio::error::address_in_use ? "another process created it meanwhile" : ec.message());
    }
    struct stat st {};
    if (::lstat(opt.path.c_str(), &st) == 0) {
      dev = st.st_dev;
      ino = st.st_ino;
    }
    acceptor->listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
      remove_file();
      acceptor.reset();
      return fail(ec.message());
    }
    return {};
  }

  // The clients held at once: max_clients, fewer when the descriptor limit
  // would leave the capture fewer than its reserve.
  void size_budget() {
    budget = static_cast<std::size_t>(opt.max_clients);
    rlimit lim{};
    if (::getrlimit(RLIMIT_NOFILE, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return;
    const std::size_t in_use = descriptors_in_use();
    const auto limit = static_cast<std::size_t>(lim.rlim_cur);
    const std::size_t room =
        limit > in_use + opt.descriptor_reserve ? limit - in_use - opt.descriptor_reserve : 0;
    if (room < budget) {
      budget = room;
      note(fmt::format(
          "--max-clients {} lowered to {}: RLIMIT_NOFILE is {} ({} open, {} kept for the capture)",
          opt.max_clients, budget, limit, in_use, opt.descriptor_reserve));
    }
  }

  void accept() {
    if (closed) return;
    acceptor->async_accept([this](const boost::system::error_code& ec, Socket s) {
      if (closed || ec == asio::error::operation_aborted) return;
      if (ec) {
        accept_failed(ec);
        return;
      }
      backoff = std::chrono::milliseconds(0);
      admit(std::move(s));
      accept();
    });
  }

  // An accept error never ends accepting: a transient one (the peer gave
  // up) is retried at once, the others (EMFILE, ENFILE, ENOBUFS, ...) after
  // a back-off, since the pending connection keeps the socket readable.
  void accept_failed(const boost::system::error_code& ec) {
    if (ec == asio::error::connection_aborted || ec == asio::error::interrupted ||
        ec == asio::error::would_block || ec == asio::error::try_again) {
      accept();
      return;
    }
    const bool first = backoff.count() == 0;
    backoff = first ? std::chrono::milliseconds(100) : std::min(backoff * 2, std::chrono::milliseconds(2000));
    if (first) {
      note(fmt::format("--socket {}: accept failed ({}); retrying with a back-off, the capture goes on",
                       opt.path, ec.message()));
    }
    retry.expires_after(backoff);
    retry.async_wait([this](const boost::system::error_code& tec) {
      if (tec || closed) return;
      accept();
    });
  }

  void admit(Socket s) {
    if (clients.size() >= budget) {
      refuse(s);
      return;
    }
    auto c = std::make_shared<Client>(std::move(s));
    clients.push_back(c);
    watch(c);
    push(c, std::make_shared<const std::string>(greeting()));
  }

  void refuse(Socket& s) {
    const std::string why =
        budget < static_cast<std::size_t>(opt.max_clients)
            ? fmt::format(
                  "too many clients: {} connected (--max-clients {}, lowered by RLIMIT_NOFILE); try again "
                  "later",
                  clients.size(), opt.max_clients)
            : fmt::format("too many clients: {} connected (--max-clients {}); try again later",
                          clients.size(), opt.max_clients);
    const std::string text = nlohmann::json{{"error", why}}.dump() + "\n";
    (void)send_some(s.native_handle(), text.data(),
                    text.size());  // a new socket's buffer takes one short line
    boost::system::error_code ignored;
    s.close(ignored);
    const auto now = Clock::now();
    if (now - last_refusal_note >= std::chrono::seconds(10)) {
      note(fmt::format("--socket {}: refused a client: {} connected (--max-clients {}{}){}", opt.path,
                       clients.size(), opt.max_clients,
                       budget < static_cast<std::size_t>(opt.max_clients)
                           ? fmt::format(", {} allowed by RLIMIT_NOFILE", budget)
                           : "",
                       refusals_unsaid ? fmt::format("; {} more refused before", refusals_unsaid) : ""));
      last_refusal_note = now;
      refusals_unsaid = 0;
    } else {
      ++refusals_unsaid;
    }
  }

  // Reads (and ignores) what a client sends, to notice when it leaves.
  void watch(const ClientPtr& c) {
    c->sock.async_read_some(asio::buffer(c->scratch),
                            [this, c](const boost::system::error_code& ec, std::size_t) {
                              if (c->gone) return;
                              if (ec) {
                                drop(c, {});
                                return;
                              }
                              watch(c);
                            });
  }

  void drop(const ClientPtr& c, std::string_view why) {
    if (c->gone) return;
    c->gone = true;
    boost::system::error_code ignored;
    c->sock.close(ignored);
    c->queue.clear();
    clients.remove(c);
    if (!why.empty()) note(fmt::format("--socket {}: dropped a client: {}", opt.path, why));
  }

  // Queues one whole line; a client with more than the cap waiting has
  // stopped reading and is dropped (a line is never cut to fit). False
  // when the client is gone.
  bool enqueue(const ClientPtr& c, const std::shared_ptr<const std::string>& text) {
    if (c->gone) return false;
    if (!c->queue.empty() && c->waiting + text->size() > opt.queue_cap) {
      drop(c, fmt::format("it stopped reading ({} KiB waiting)", c->waiting / 1024));
      return false;
    }
    c->queue.push_back(text);
    c->waiting += text->size();
    return true;
  }

  void push(const ClientPtr& c, const std::shared_ptr<const std::string>& text) {
    if (enqueue(c, text)) pump(c);
  }

  // Sends what the socket takes now; waits for writability for the rest.
  // False when the client failed (dropped).
  bool send_now(const ClientPtr& c) {
    while (!c->queue.empty()) {
      const std::string& front = *c->queue.front();
      const ssize_t n = send_some(c->sock.native_handle(), front.data() + c->sent, front.size() - c->sent);
      if (n < 0) {
        drop(c, {});  // it left (EPIPE, ECONNRESET)
        return false;
      }
      if (n == 0) return true;
      c->sent += static_cast<std::size_t>(n);
      c->waiting -= static_cast<std::size_t>(n);
      if (c->sent == front.size()) {
        c->queue.pop_front();
        c->sent = 0;
      }
    }
    return true;
  }

  void pump(const ClientPtr& c) {
    if (c->writing || !send_now(c) || c->queue.empty()) return;
    c->writing = true;
    c->sock.async_wait(asio::socket_base::wait_write, [this, c](const boost::system::error_code& ec) {
      c->writing = false;
      if (ec || c->gone) return;
      pump(c);
    });
  }

  void remove_file() {
    struct stat st {};
    if (ino != 0 && ::lstat(opt.path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode) && st.st_dev == dev &&
        st.st_ino == ino) {
      ::unlink(opt.path.c_str());
    }
    ino = 0;
  }

  // The clients' last chance: poll() them all together until their queues
  // are empty or the linger is over.
  void linger() {
    const auto deadline = Clock::now() + opt.linger;
    for (;;) {
      std::vector<pollfd> fds;
      std::vector<ClientPtr> who;
      for (const auto& c : clients) {
        if (!c->gone && !c->queue.empty()) {
          fds.push_back({c->sock.native_handle(), POLLOUT, 0});
          who.push_back(c);
        }
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (fds.empty() || left.count() <= 0) return;
      const int n = ::poll(fds.data(), fds.size(), static_cast<int>(left.count()) + 1);
      if (n < 0 && errno != EINTR) return;
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) {
          drop(who[i], {});
        } else if (fds[i].revents & POLLOUT) {
          (void)send_now(who[i]);
        }
      }
    }
  }

  void close(const std::string* last) {
    if (closed) return;
    closed = true;
    boost::system::error_code ec;
    retry.cancel();
    if (acceptor) acceptor->close(ec);
    if (last) {
      const auto text = std::make_shared<const std::string>(*last);
      for (auto it = clients.begin(); it != clients.end();) {
        auto c = *it++;  // enqueue may drop c
        if (enqueue(c, text)) (void)send_now(c);
      }
      linger();
    }
    for (auto& c : clients) {
      c->gone = true;
      c->sock.close(ec);
    }
    clients.clear();
    remove_file();
  }
};

LiveSocket::LiveSocket(asio::io_context& io, LiveSocketOptions opt, Greeting greeting, Note note)
    : impl_(std::make_unique<Impl>(io, std::move(opt), std::move(greeting), std::move(note))) {}

LiveSocket::~LiveSocket() { impl_->close(nullptr); }

Result<void> LiveSocket::open() {
  if (auto ok = impl_->check_path(); !ok) return ok;
  if (auto ok = impl_->listen(); !ok) return ok;
  impl_->size_budget();
  impl_->accept();
  return {};
}

void LiveSocket::publish(const std::string& line) {
  if (impl_->closed || impl_->clients.empty()) return;
  const auto text = std::make_shared<const std::string>(line);
  for (auto it = impl_->clients.begin(); it != impl_->clients.end();) {
    auto c = *it++;  // push may drop c
    impl_->push(c, text);
  }
}

void LiveSocket::close(const std::string& last) { impl_->close(&last); }

std::size_t LiveSocket::clients() const noexcept { return impl_->clients.size(); }

}  // namespace gyro::capture
