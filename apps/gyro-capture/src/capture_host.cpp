#include "capture_host.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

namespace gyro::capture {

RawRecorder::~RawRecorder() { (void)close(); }

Result<void> RawRecorder::open(const std::string& path) {
  (void)close();
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) return make_error(Errc::io_error, fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  path_ = path;
  return {};
}

Result<void> RawRecorder::append(std::span<const std::uint8_t> bytes) {
  if (!file_ || bytes.empty()) return {};
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || std::fflush(file_) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  return {};
}

Result<void> RawRecorder::close() {
  if (!file_) return {};
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) return make_error(Errc::io_error, fmt::format("{}: close failed: {}", path_, std::strerror(errno)));
  return {};
}

Result<void> CaptureHost::begin_run(const RunStart& run) {
  if (auto ok = files_.begin(run); !ok) return ok;
  if (on_begin) on_begin(run);
  if (on_note) on_note(fmt::format("N={} round {}: writing {}", run.samples, run.round, files_.current()->string()));
  return {};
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
