// gyro-report's inputs: finding logs, fitting them as streams, and reading
// given per-round coefficients.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "gyro/log.h"
#include "gyro/rounds_reader.h"
#include "gyro/run_fit.h"
#include "report.h"

namespace gyro::report {
namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Result<std::vector<fs::path>> collect_logs(const std::vector<std::string>& paths, bool include_partial,
                                           const Diagnostics& diag) {
  std::vector<fs::path> logs;
  auto take = [&](const fs::path& p) {
    const std::string name = p.filename().string();
    if (ends_with(name, ".partial")) {
      if (!include_partial) {
        diag.note(fmt::format("note: skipping {} (a run cut short; --include-partial reads it)",
                              p.generic_string()));
        return;
      }
      logs.push_back(p);
    } else if (ends_with(name, ".csv")) {
      logs.push_back(p);
    }
  };
  for (const std::string& arg : paths) {
    const fs::path p(arg);
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (ec || !fs::exists(st)) {
      return make_error(Errc::io_error, fmt::format("{}: no such file or directory", arg));
    }
    if (fs::is_directory(st)) {
      std::vector<fs::path> found;
      fs::recursive_directory_iterator it(p, fs::directory_options::follow_directory_symlink, ec), end;
      for (; !ec && it != end; it.increment(ec)) {
        if (it->is_regular_file(ec)) found.push_back(it->path());
      }
      if (ec)
        return make_error(Errc::io_error, fmt::format("{}: cannot read directory: {}", arg, ec.message()));
      std::sort(found.begin(), found.end());
      for (const auto& f : found) take(f);
    } else if (ends_with(p.filename().string(), ".partial")) {
      take(p);
    } else {
      logs.push_back(p);  // a file named explicitly is read whatever its extension
    }
  }
  if (logs.empty()) {
    std::string all;
    for (const auto& a : paths) all += (all.empty() ? "" : ", ") + a;
    return make_error(Errc::not_found, fmt::format("no run logs (*.csv) found in {}", all));
  }
  return logs;
}

Result<std::vector<RunFit>> fit_logs(const std::vector<fs::path>& logs, double target_deg,
                                     const Diagnostics& diag, std::vector<RunTrace>* traces,
                                     std::vector<RunInterval>* intervals,
                                     std::vector<RunStillness>* stillness) {
  std::vector<RunFit> runs;
  runs.reserve(logs.size());
  using clock = std::chrono::steady_clock;
  auto last_progress = clock::now();
  bool progress_shown = false;
  std::uintmax_t bytes_done = 0;
  std::uintmax_t bytes_total = 0;
  if (diag.progress) {
    for (const auto& p : logs) {
      std::error_code ec;
      const auto size = fs::file_size(p, ec);
      if (!ec) bytes_total += size;
    }
  }
  auto show = [&](std::size_t index, std::uint64_t rows, bool force) {
    if (!diag.progress) return;
    const auto now = clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(200)) return;
    last_progress = now;
    progress_shown = true;
    fmt::print(stderr, "\r\x1b[Kreading log {}/{} ({:.0f}/{:.0f} MB), {} rows of {}", index + 1, logs.size(),
               static_cast<double>(bytes_done) / 1e6, static_cast<double>(bytes_total) / 1e6, rows,
               logs[index].filename().string());
    std::fflush(stderr);
  };

  for (std::size_t i = 0; i < logs.size(); ++i) {
    const std::string source = logs[i].generic_string();
    std::optional<MinMaxDecimator> trace;
    if (traces != nullptr) trace.emplace(kTracePoints);
    show(i, 0, false);
    RunFitOptions options;
    options.target_deg = target_deg;
    options.on_batch = [&](std::span<const LogRow> rows, std::uint64_t rows_so_far) {
      if (trace) {
        for (const LogRow& row : rows) trace->add(row.t_s, row.yaw_deg);
      }
      show(i, rows_so_far, false);
    };
    auto fit = fit_run_log(logs[i], options);
    if (!fit) return std::move(fit).error();
    if (progress_shown) fmt::print(stderr, "\r\x1b[K");
    for (const std::string& w : fit->warnings) diag.note("warning: " + w);
    const LogInfo& info = fit->info;
    runs.push_back(RunFit::from_fit(info.samples, info.round, fit->line, source));
    if (trace) traces->push_back(RunTrace{info.samples, info.round, source, trace->points()});
    if (intervals != nullptr) {
      const auto ms = info.get("interval_ms");
      intervals->push_back(RunInterval{source, ms ? std::optional<std::string>(*ms) : std::nullopt});
    }
    if (stillness != nullptr) {
      std::optional<double> sd;
      if (const auto v = info.get("stillness_sd_dps")) sd = parse_log_number(*v);
      stillness->push_back(RunStillness{info.samples, info.round, source, sd});
    }
    std::error_code ec;
    const auto size = fs::file_size(logs[i], ec);
    if (!ec) bytes_done += size;
  }
  if (progress_shown) {
    fmt::print(stderr, "\r\x1b[Kread {} logs ({:.0f} MB)\n", logs.size(),
               static_cast<double>(bytes_done) / 1e6);
  }
  return runs;
}

ReadingIntervalChoice choose_reading_interval(const std::vector<RunInterval>& runs, double step_s) {
  ReadingIntervalChoice c;
  const std::string fallback = fmt::format("the paper's {:g} ms is used", kPaperReadingIntervalS * 1e3);
  if (runs.empty()) {
    c.note = "no run logs (--rounds): " + fallback;
    return c;
  }
  std::size_t missing = 0;
  const RunInterval* first_missing = nullptr;
  for (const RunInterval& r : runs) {
    if (!r.interval_ms) {
      ++missing;
      if (first_missing == nullptr) first_missing = &r;
    }
  }
  if (missing > 0) {
    c.note = fmt::format("{} of {} logs have no interval_ms metadata (e.g. {}): {}", missing, runs.size(),
                         first_missing->source, fallback);
    return c;
  }
  std::optional<double> first_ms;
  const RunInterval* first_run = nullptr;
  for (const RunInterval& r : runs) {
    const auto ms = parse_log_number(*r.interval_ms);
    if (!ms || !(*ms > 0.0) || *ms > 10000.0) {
      c.note = fmt::format("{}: interval_ms '{}' is not a number of milliseconds in (0, 10000]: {}", r.source,
                           *r.interval_ms, fallback);
      return c;
    }
    if (!first_ms) {
      first_ms = *ms;
      first_run = &r;
    } else if (std::fabs(*ms - *first_ms) > 1e-9 * *first_ms) {
      c.note = fmt::format("the logs disagree on interval_ms ({} in {}, {} in {}): {}",
                           *first_run->interval_ms, first_run->source, *r.interval_ms, r.source, fallback);
      return c;
    }
  }
  const double interval_s = *first_ms * 1e-3;
  const double steps = interval_s / step_s;
  if (std::fabs(steps - std::round(steps)) > 1e-6) {
    c.note = fmt::format(
        "the logs' interval_ms {} is not a whole number of the Monte Carlo's {:g} ms integration steps: {}",
        *first_run->interval_ms, step_s * 1e3, fallback);
    return c;
  }
  c.interval_s = interval_s;
  c.from_logs = true;
  return c;
}

Result<std::vector<RunFit>> read_rounds(const fs::path& path) { return gyro::read_rounds(path); }

}  // namespace gyro::report
