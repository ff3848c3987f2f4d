// The buffered text file of the log writers (see text_file_writer.h).
#include "text_file_writer.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <utility>

namespace gyro::detail {

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

Result<TextFileWriter> TextFileWriter::create(const std::filesystem::path& path, CreateMode mode) {
  TextFileWriter w;
  w.path_ = path;
  // exclusive: O_EXCL makes the kernel refuse any existing entry, a symlink
  // too (O_EXCL never follows one); O_NOFOLLOW says so once more.
  const int how = mode == CreateMode::exclusive ? O_EXCL | O_NOFOLLOW : O_TRUNC;
  w.fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | how, 0644);
  if (w.fd_ < 0) {
    const int err = errno;
    if (err == EEXIST || err == ELOOP) {
      return make_error(
          Errc::io_error,
          fmt::format("{}: exists already (a file or a symlink): not overwritten", path.string()));
    }
    return make_error(Errc::io_error, fmt::format("{}: cannot create: {}", path.string(), errno_text(err)));
  }
  w.buffer_.reserve(kBufferBytes + 4096);
  return w;
}

TextFileWriter::TextFileWriter(TextFileWriter&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      closed_(other.closed_),
      buffer_(std::move(other.buffer_)),
      failure_(std::move(other.failure_)) {}

TextFileWriter& TextFileWriter::operator=(TextFileWriter&& other) noexcept {
  if (this != &other) {
    release();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    closed_ = other.closed_;
    buffer_ = std::move(other.buffer_);
    failure_ = std::move(other.failure_);
  }
  return *this;
}

TextFileWriter::~TextFileWriter() { release(); }

void TextFileWriter::release() noexcept {
  if (fd_ >= 0) {
    (void)push();
    ::close(fd_);
    fd_ = -1;
  }
}

bool TextFileWriter::push() {
  if (failure_) return false;
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      failure_ = Error{Errc::io_error, fmt::format("{}: write failed: {}", path_.string(), errno_text(errno))};
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
  return true;
}

std::optional<Error> TextFileWriter::unusable() const {
  if (failure_) return failure_;
  if (closed_) return Error{Errc::io_error, fmt::format("{}: write after close", path_.string())};
  return std::nullopt;
}

Result<void> TextFileWriter::push_if_full() {
  if (buffer_.size() >= kBufferBytes && !push()) return *failure_;
  return {};
}

Result<void> TextFileWriter::flush(bool durable) {
  if (failure_) return *failure_;
  if (closed_) return {};
  if (!push()) return *failure_;
  if (durable && ::fsync(fd_) != 0) {
    failure_ = Error{Errc::io_error, fmt::format("{}: fsync failed: {}", path_.string(), errno_text(errno))};
    return *failure_;
  }
  return {};
}

Result<void> TextFileWriter::write_at(std::uint64_t offset, std::string_view bytes) {
  if (auto bad = unusable()) return *bad;
  if (!push()) return *failure_;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n =
        ::pwrite(fd_, bytes.data() + done, bytes.size() - done, static_cast<off_t>(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      failure_ =
          Error{Errc::io_error, fmt::format("{}: write failed: {}", path_.string(), errno_text(errno))};
      return *failure_;
    }
    done += static_cast<std::size_t>(n);
  }
  return {};
}

Result<void> TextFileWriter::close() {
  if (closed_) {
    if (failure_) return *failure_;
    return {};
  }
  closed_ = true;
  (void)push();
  const int fd = std::exchange(fd_, -1);
  if (fd >= 0 && ::close(fd) != 0 && !failure_) {
    failure_ = Error{Errc::io_error, fmt::format("{}: close failed: {}", path_.string(), errno_text(errno))};
  }
  if (failure_) return *failure_;
  return {};
}

}  // namespace gyro::detail
