#include "run_files.h"

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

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

Result<std::vector<std::pair<int, int>>> plan_runs(const fs::path& dir, const std::vector<std::pair<int, int>>& runs,
                                                   bool resume) {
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
  std::error_code ec;
  if (fs::exists(partial_, ec)) {
    for (int k = 1;; ++k) {
      fs::path aside = partial_;
      aside += fmt::format(".{}", k);
      if (!fs::exists(aside, ec)) {
        fs::rename(partial_, aside, ec);
        if (ec) {
          return make_error(Errc::io_error, fmt::format("{}: cannot move the earlier attempt aside: {}",
                                                        partial_.string(), ec.message()));
        }
        break;
      }
    }
  }
  std::vector<std::pair<std::string, std::string>> meta = run.metadata;
  meta.insert(meta.end(), metadata_.begin(), metadata_.end());
  meta.emplace_back("started_at", utc_now_iso8601());
  std::vector<std::string> columns;
  if (run.extended) columns.emplace_back("t_dev_s");
  extended_ = run.extended;
  auto writer = LogWriter::create(partial_, run.samples, run.round, meta, columns);
  if (!writer) return std::move(writer).error();
  if (auto ok = writer->flush(); !ok) return ok;
  writer_.emplace(std::move(*writer));
  return {};
}

Result<void> RunFiles::write(const Reading& reading) {
  if (!writer_) return make_error(Errc::invalid_argument, "no run log is open");
  std::array<double, 1> extra{reading.t_dev_s.value_or(0.0)};
  std::span<const double> extras;
  if (extended_) extras = extra;
  if (auto ok = writer_->write_row(reading.seq, reading.t_s, reading.yaw_deg, extras); !ok) return ok;
  return writer_->flush();
}

Result<void> RunFiles::end(bool completed) {
  if (!writer_) return {};
  Result<void> closed = completed ? writer_->flush(true) : Result<void>{};
  Result<void> c = writer_->close();
  writer_.reset();
  if (!closed) return closed;
  if (!c) return c;
  if (!completed) return {};
  std::error_code ec;
  fs::rename(partial_, final_, ec);
  if (ec) {
    return make_error(Errc::io_error,
                      fmt::format("{}: cannot rename to {}: {}", partial_.string(), final_.string(), ec.message()));
  }
  finished_.push_back(final_);
  return {};
}

}  // namespace gyro::capture
