#include "run_files.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

#include "file_publish.h"

namespace gyro::capture {
namespace fs = std::filesystem;

std::string run_file_name(int samples, int round) { return fmt::format("n{}_r{}.csv", samples, round); }

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> buf{};
  const std::size_t n = std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return std::string(buf.data(), n);
}

Result<void> prepare_out_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(Errc::io_error, fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  if (!fs::is_directory(dir, ec)) {
    return make_error(Errc::io_error, fmt::format("{}: not a directory", dir.string()));
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return make_error(Errc::io_error,
                      fmt::format("{}: the output directory is not writable: {}", dir.string(), std::strerror(errno)));
  }
  return {};
}

Result<std::vector<std::pair<int, int>>> plan_runs(const fs::path& dir,
                                                   const std::vector<std::pair<int, int>>& runs,
                                                   bool resume) {
  if (auto ok = prepare_out_dir(dir); !ok) return ok.error();
  std::error_code ec;
  std::vector<std::pair<int, int>> todo;
  for (const auto& run : runs) {
    const fs::path final_path = dir / run_file_name(run.first, run.second);
    const bool exists = fs::exists(final_path, ec);
    if (exists && !resume) {
      return make_error(Errc::invalid_argument,
                        fmt::format("{}: exists already; use --resume to continue the campaign or another --out",
                                    final_path.string()));
    }
    if (!exists) todo.push_back(run);
  }
  return todo;
}

Result<void> RunFiles::move_aside(const fs::path& partial) {
  struct stat st {};
  if (::lstat(partial.c_str(), &st) != 0) {
    if (errno == ENOENT) return {};
    return make_error(Errc::io_error, fmt::format("{}: {}", partial.string(), std::strerror(errno)));
  }
  // Only an earlier attempt (a regular file) is moved: anything else was not
  // made by gyro-capture and is left alone for the operator to look at.
  if (!S_ISREG(st.st_mode)) {
    return make_error(Errc::io_error,
                      fmt::format("{}: not a regular file (a symlink?): refused, nothing is written "
                                  "through it; remove it to run this campaign here",
                                  partial.string()));
  }
  for (int k = 1;; ++k) {
    fs::path aside = partial;
    aside += fmt::format(".{}", k);
    const int err = rename_no_replace(partial, aside);
    if (err == 0) return sync_directory(dir_);
    if (err != EEXIST) {
      return make_error(Errc::io_error, fmt::format("{}: cannot move the earlier attempt aside to {}: {}",
                                                    partial.string(), aside.string(), std::strerror(err)));
    }
  }
}

RunFiles::RunFiles(fs::path dir, std::vector<std::pair<std::string, std::string>> metadata)
    : dir_(std::move(dir)), metadata_(std::move(metadata)) {}

std::optional<fs::path> RunFiles::current() const {
  if (!writer_) return std::nullopt;
  return partial_;
}

Result<void> RunFiles::begin(const RunStart& run) {
  if (writer_) return make_error(Errc::invalid_argument, "a run log is open already");
  final_ = dir_ / run_file_name(run.samples, run.round);
  partial_ = final_;
  partial_ += ".partial";
  if (auto ok = move_aside(partial_); !ok) return ok;
  std::vector<std::pair<std::string, std::string>> meta = run.metadata;
  meta.insert(meta.end(), metadata_.begin(), metadata_.end());
  meta.emplace_back("started_at", utc_now_iso8601());
  std::vector<std::string> columns;
  if (run.extended) columns.emplace_back("t_dev_s");
  extended_ = run.extended;
  // exclusive: whatever appeared at the name since move_aside (a symlink
  // planted there) is refused, never followed or truncated.
  auto writer =
      LogWriter::create(partial_, run.samples, run.round, meta, columns, CreateMode::exclusive, run.reserved);
  if (!writer) return std::move(writer).error();
  if (auto ok = writer->flush(true); !ok) return ok;
  if (auto ok = sync_directory(dir_); !ok) return ok;
  writer_.emplace(std::move(*writer));
  sync_.emplace(kSyncRows, kSyncAge, SyncPolicy::Clock::now());
  return {};
}

Result<void> RunFiles::write(const Reading& reading) {
  if (!writer_) return make_error(Errc::invalid_argument, "no run log is open");
  std::array<double, 1> extra{reading.t_dev_s.value_or(0.0)};
  std::span<const double> extras;
  if (extended_) extras = extra;
  if (auto ok = writer_->write_row(reading.seq, reading.t_s, reading.yaw_deg, extras); !ok) return ok;
  const auto now = SyncPolicy::Clock::now();
  const bool durable = sync_->row_written(now);
  if (auto ok = writer_->flush(durable); !ok) return ok;
  if (durable) sync_->synced(now);
  return {};
}

Result<void> RunFiles::fill(std::string_view key, std::string_view value) {
  if (!writer_) return make_error(Errc::invalid_argument, "no run log is open");
  return writer_->fill_reserved(key, value);
}

Result<void> RunFiles::end(bool completed) {
  if (!writer_) return {};
  // fsync before the rename (and for a run cut short, so that its .partial
  // keeps what was received).
  Result<void> synced = writer_->flush(true);
  Result<void> c = writer_->close();
  writer_.reset();
  sync_.reset();
  if (!synced) return synced;
  if (!c) return c;
  if (!completed) return {};
  if (auto ok = publish_no_replace(partial_, final_); !ok) return ok;
  finished_.push_back(final_);
  return {};
}

}  // namespace gyro::capture
