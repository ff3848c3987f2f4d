// text_file_writer.h (internal to libgyro): a buffered text file written
// with plain write(2), the I/O half of every log writer (gyro::LogWriter,
// gyro::RateLogWriter). Callers append text to buffer(); push_if_full()
// writes it out past 64 KiB, flush() at once (fsync when durable). The first
// failure (disk full, a closed descriptor) is kept: every later call returns
// it, so a writer never reports success after losing data. Not installed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "gyro/create_mode.h"
#include "gyro/result.h"

namespace gyro::detail {

class TextFileWriter {
 public:
  /// Bytes buffered before push_if_full() writes them out.
  static constexpr std::size_t kBufferBytes = std::size_t{64} << 10;

  /// Creates `path`, mode 0644, as `mode` says (truncating, or exclusive:
  /// io_error "exists already" when anything, a symlink included, is there).
  /// io_error when it cannot.
  static Result<TextFileWriter> create(const std::filesystem::path& path,
                                       CreateMode mode = CreateMode::truncate);

  TextFileWriter(TextFileWriter&& other) noexcept;
  TextFileWriter& operator=(TextFileWriter&& other) noexcept;
  TextFileWriter(const TextFileWriter&) = delete;
  TextFileWriter& operator=(const TextFileWriter&) = delete;
  /// Writes what is buffered (errors are lost here: call close()).
  ~TextFileWriter();

  /// The text not yet written; append to it.
  [[nodiscard]] std::string& buffer() noexcept { return buffer_; }
  /// Writes the buffer out when it holds kBufferBytes or more.
  Result<void> push_if_full();
  /// Writes the buffer out now (and fsync when `durable`).
  Result<void> flush(bool durable);
  /// Writes the buffer out, then overwrites `bytes.size()` bytes of the file
  /// at `offset` (which must lie within what has been written), leaving the
  /// file's end where it was. The same failure rules as every write.
  Result<void> write_at(std::uint64_t offset, std::string_view bytes);
  /// Writes the buffer out and closes; the same outcome on a second call.
  Result<void> close();
  /// An error if the writer has failed or was closed (for a write).
  [[nodiscard]] std::optional<Error> unusable() const;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  TextFileWriter() = default;
  bool push();
  void release() noexcept;

  std::filesystem::path path_;
  int fd_ = -1;
  bool closed_ = false;
  std::string buffer_;
  std::optional<Error> failure_;
};

/// strerror for `err`, thread-safe.
std::string errno_text(int err);

}  // namespace gyro::detail
