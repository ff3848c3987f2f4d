#include "capture_host.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace gyro::capture {

RawRecorder::~RawRecorder() { (void)close(); }

Result<std::string> RawRecorder::open(const std::string& path, bool keep_existing) {
  (void)close();
  if (!keep_existing) {
    file_ = std::fopen(path.c_str(), "wbe");
    if (!file_)
      return make_error(Errc::io_error, fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
    path_ = path;
    sync_.synced(SyncPolicy::Clock::now());
    return path_;
  }
  // The first name that can be created: O_EXCL makes taking it atomic, so
  // two campaigns never share one, and never follows a symlink.
  for (int k = 0;; ++k) {
    const std::string name = k == 0 ? path : fmt::format("{}.{}", path, k);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      return make_error(Errc::io_error, fmt::format("{}: cannot create: {}", name, std::strerror(errno)));
    }
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
      const int err = errno;
      ::close(fd);
      return make_error(Errc::io_error, fmt::format("{}: cannot open: {}", name, std::strerror(err)));
    }
    path_ = name;
    sync_.synced(SyncPolicy::Clock::now());
    return path_;
  }
}

Result<void> RawRecorder::append(std::span<const std::uint8_t> bytes) {
  if (!file_ || bytes.empty()) return {};
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || std::fflush(file_) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  const auto now = SyncPolicy::Clock::now();
  if (sync_.row_written(now)) {
    // EINVAL: a device or a pipe (/dev/full, a FIFO), which cannot be synced.
    if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) {
      return make_error(Errc::io_error, fmt::format("{}: fsync failed: {}", path_, std::strerror(errno)));
    }
    sync_.synced(now);
  }
  return {};
}

Result<void> RawRecorder::close() {
  if (!file_) return {};
  // fsync: the recording survives a power cut once the campaign is over.
  // EINVAL: a device or a pipe (/dev/full, a FIFO), which cannot be synced.
  int rc = std::fflush(file_);
  if (rc == 0 && ::fsync(::fileno(file_)) != 0 && errno != EINVAL) rc = -1;
  int err = errno;
  if (std::fclose(file_) != 0 && rc == 0) {
    rc = -1;
    err = errno;
  }
  file_ = nullptr;
  if (rc != 0)
    return make_error(Errc::io_error, fmt::format("{}: close failed: {}", path_, std::strerror(err)));
  return {};
}

Result<void> CaptureHost::begin_run(const RunStart& run) {
  if (auto ok = files_.begin(run); !ok) return ok;
  if (on_begin) on_begin(run);
  if (on_note) on_note(fmt::format("N={} round {}: writing {}", run.samples, run.round, files_.current()->string()));
  return {};
}

Result<void> CaptureHost::fill_run_metadata(std::string_view key, std::string_view value) {
  return files_.fill(key, value);
}

Result<void> CaptureHost::end_run(bool completed, std::string_view reason) {
  const auto partial = files_.current();
  auto ok = files_.end(completed);
  if (on_end) on_end(completed && ok);
  if (on_note && partial) {
    if (!ok) {
      on_note(fmt::format("{}: {}", partial->string(), ok.error().message));
    } else if (completed) {
      on_note(fmt::format("wrote {}", files_.finished().back().string()));
    } else {
      on_note(fmt::format("run cut short ({}): kept {}", reason, partial->string()));
    }
  }
  return ok;
}

}  // namespace gyro::capture
