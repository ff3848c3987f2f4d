// capture_host.h: the SessionHost of the real program: logs through
// RunFiles, bytes through callbacks (the port, or nothing for a replay),
// messages to a line printer (stderr or the UI).
#pragma once

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "file_publish.h"
#include "run_files.h"
#include "session.h"

namespace gyro::capture {

/// Appends every received byte to a file (--raw-out), pushed to the OS at
/// each append (a crash of the program loses nothing) and fsynced at the
/// first append a second or more after the last fsync and at close (a power
/// cut loses at most about a second of bytes). With --resume an earlier recording is never truncated: the
/// resumed campaign records into the first free FILE.K (K >= 1), so each
/// attempt's file stays exactly the bytes that attempt received, a
/// recording `--replay` can read on its own.
class RawRecorder {
 public:
  RawRecorder() = default;
  RawRecorder(const RawRecorder&) = delete;
  RawRecorder& operator=(const RawRecorder&) = delete;
  ~RawRecorder();
  /// Creates `path`, truncating it; with `keep_existing` (--resume) a file
  /// (or anything) at `path` is kept and the first free `path`.K (K >= 1)
  /// is created instead (exclusively: never through a symlink). Returns the
  /// path recorded into; io_error when it cannot be created.
  Result<std::string> open(const std::string& path, bool keep_existing = false);
  /// Appends bytes (no-op when not open); io_error on a failed write.
  Result<void> append(std::span<const std::uint8_t> bytes);
  /// Flushes, fsyncs and closes; io_error when that fails.
  Result<void> close();
  [[nodiscard]] bool is_open() const noexcept { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  SyncPolicy sync_{0, std::chrono::seconds(1), SyncPolicy::Clock::now()};
};

/// SessionHost over RunFiles and callbacks.
class CaptureHost : public SessionHost {
 public:
  std::function<void(std::span<const std::uint8_t>)> on_send;  ///< bytes to the device
  std::function<std::size_t()> on_flush;                       ///< discard the port's input; bytes discarded
  std::function<void(std::string_view)> on_prompt;             ///< ask the operator
  std::function<void(std::string_view)> on_note;               ///< a message line
  std::function<void(const RunStart&)> on_begin;               ///< a run's log was opened
  std::function<void(const Reading&)> on_reading;              ///< a reading was written
  std::function<void(bool)> on_end;                            ///< a run ended (completed?)
  std::function<Time()> on_clock;                              ///< the live clock (unset: none)

  explicit CaptureHost(RunFiles& files) : files_(files) {}

  std::size_t flush_input() override { return on_flush ? on_flush() : 0; }
  void send(std::span<const std::uint8_t> bytes) override {
    if (on_send) on_send(bytes);
  }
  Result<void> begin_run(const RunStart& run) override;
  Result<void> write_reading(const Reading& reading) override {
    auto ok = files_.write(reading);
    if (ok && on_reading) on_reading(reading);
    return ok;
  }
  Result<void> fill_run_metadata(std::string_view key, std::string_view value) override;
  Result<void> end_run(bool completed, std::string_view reason) override;
  void prompt(std::string_view text) override {
    if (on_prompt) on_prompt(text);
  }
  void note(std::string_view text) override {
    if (on_note) on_note(text);
  }
  std::optional<Time> clock() override {
    if (on_clock) return on_clock();
    return std::nullopt;
  }

 private:
  RunFiles& files_;
};

}  // namespace gyro::capture
