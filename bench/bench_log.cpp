// gyro-bench-log: how fast libgyro reads and fits a long run log.
//
// Writes a log of --rows rows (default 10^7) in the contract format
// (`seq,t_s,yaw_deg`, 6 decimals, written by gyro::LogWriter) into a fresh
// temporary directory, then times, --repeat times each:
//   read:      gyro::LogReader over the file, every batch touched;
//   read+fit:  gyro::fit_run_log (what gyro-report runs for each log);
//   raw read:  read(2) in 1 MiB blocks counting '\n' with memchr (the
//              ceiling: what the disk cache and memory give any parser);
// and prints MB/s (10^6 bytes) and rows/s of the best and the median pass
// by wall time, the best by CPU time (the fair figure on a shared, busy
// machine: other processes' time is not counted), and the peak resident memory
// (getrusage ru_maxrss) against the targets (>= 1000 MB/s parse, <= 64 MiB).
// The temporary directory is removed afterwards unless --keep.
// --file PATH times an existing log instead (never deleted).
//
// The file was just written, so it is in the page cache: these are warm
// numbers (as for the peers quoted in bench/README.md).
#include <fcntl.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/log.h"
#include "gyro/run_fit.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::uint64_t rows = 10'000'000;
  int repeat = 3;
  bool keep = false;
  std::string file;  // an existing log to time instead of a generated one
  std::string tmp_parent;
};

[[noreturn]] void usage(const char* argv0, int code) {
  std::fprintf(code == 0 ? stdout : stderr,
               "usage: %s [--rows N] [--repeat K] [--keep] [--tmpdir DIR] [--file LOG]\n"
               "  --rows N     rows of the generated log (default 10000000)\n"
               "  --repeat K   timed passes of each kind (default 3; best and median shown)\n"
               "  --keep       keep the generated log (its path is printed)\n"
               "  --tmpdir DIR where to make the temporary directory (default $TMPDIR or /tmp)\n"
               "  --file LOG   time this existing log instead of generating one\n",
               argv0);
  std::exit(code);
}

Options parse_args(int argc, char** argv) {
  Options o;
  const char* env_tmp = std::getenv("TMPDIR");
  o.tmp_parent = env_tmp != nullptr && *env_tmp != '\0' ? env_tmp : "/tmp";
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0], 2);
      return argv[++i];
    };
    if (a == "--rows") {
      o.rows = std::strtoull(value().c_str(), nullptr, 10);
    } else if (a == "--repeat") {
      o.repeat = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--tmpdir") {
      o.tmp_parent = value();
    } else if (a == "--file") {
      o.file = value();
    } else if (a == "-h" || a == "--help") {
      usage(argv[0], 0);
    } else {
      usage(argv[0], 2);
    }
  }
  if (o.rows < 2) usage(argv[0], 2);
  return o;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// CPU seconds of this (single-threaded) process: unlike wall time, it does
/// not count the time other processes on a shared machine took.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double peak_rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// A drifting yaw: a slope of 0.0033 deg/s (the paper's N = 1000) plus
/// white noise, sampled every 15 ms as the paper's capture does.
bool generate(const fs::path& path, std::uint64_t rows) {
  auto w = gyro::LogWriter::create(path, 1000, 1, {{"interval_ms", "15"}, {"generator", "gyro-bench-log"}});
  if (!w) {
    std::fprintf(stderr, "gyro-bench-log: %s\n", w.error().message.c_str());
    return false;
  }
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.07);
  for (std::uint64_t i = 0; i < rows; ++i) {
    const double t_s = 0.015 * static_cast<double>(i);
    if (auto r = w->write_row(i, t_s, 0.0033 * t_s + noise(rng)); !r) {
      std::fprintf(stderr, "gyro-bench-log: %s\n", r.error().message.c_str());
      return false;
    }
  }
  if (auto r = w->close(); !r) {
    std::fprintf(stderr, "gyro-bench-log: %s\n", r.error().message.c_str());
    return false;
  }
  return true;
}

struct Pass {
  double seconds = 0.0;
  double cpu = 0.0;
  std::uint64_t rows = 0;
  double checksum = 0.0;  // keeps the work observable
  bool ok = false;
};

// read+fit is gyro::fit_run_log, the call gyro-report makes for each log.
Pass time_read(const fs::path& path, bool fit) {
  Pass p;
  const auto start = Clock::now();
  const double cpu_start = cpu_seconds();
  if (fit) {
    auto result = gyro::fit_run_log(path);
    if (!result) {
      std::fprintf(stderr, "gyro-bench-log: %s\n", result.error().message.c_str());
      return p;
    }
    p.rows = result->line.points;
    p.checksum = result->line.slope;
  } else {
    auto reader = gyro::LogReader::open(path);
    if (!reader) {
      std::fprintf(stderr, "gyro-bench-log: %s\n", reader.error().message.c_str());
      return p;
    }
    double sum = 0.0;
    for (;;) {
      auto batch = reader->next_batch();
      if (!batch) {
        std::fprintf(stderr, "gyro-bench-log: %s\n", batch.error().message.c_str());
        return p;
      }
      if (batch->empty()) break;
      for (const gyro::LogRow& row : *batch) sum += row.yaw_deg;
    }
    p.rows = reader->rows_read();
    p.checksum = sum;
  }
  p.seconds = seconds_since(start);
  p.cpu = cpu_seconds() - cpu_start;
  p.ok = true;
  return p;
}

Pass time_raw(const fs::path& path) {
  Pass p;
  const auto start = Clock::now();
  const double cpu_start = cpu_seconds();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return p;
  std::vector<char> buf(std::size_t{1} << 20);
  std::uint64_t lines = 0;
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n <= 0) break;
    const char* s = buf.data();
    const char* const e = s + n;
    while (const void* nl = std::memchr(s, '\n', static_cast<std::size_t>(e - s))) {
      ++lines;
      s = static_cast<const char*>(nl) + 1;
    }
  }
  ::close(fd);
  p.seconds = seconds_since(start);
  p.cpu = cpu_seconds() - cpu_start;
  p.rows = lines;
  p.ok = true;
  return p;
}

void report(const char* what, std::vector<Pass> passes, double bytes) {
  std::sort(passes.begin(), passes.end(), [](const Pass& a, const Pass& b) { return a.seconds < b.seconds; });
  const Pass& best = passes.front();
  const Pass& median = passes[passes.size() / 2];
  double best_cpu = best.cpu;
  for (const Pass& p : passes) best_cpu = std::min(best_cpu, p.cpu);
  std::printf("%-9s %7.3f s %6.0f MB/s %5.1f Mrows/s | median %7.3f s %6.0f MB/s | cpu %7.3f s %6.0f MB/s\n",
              what, best.seconds, bytes / 1e6 / best.seconds, static_cast<double>(best.rows) / 1e6 / best.seconds,
              median.seconds, bytes / 1e6 / median.seconds, best_cpu, bytes / 1e6 / best_cpu);
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_args(argc, argv);
  fs::path dir;
  fs::path log = opt.file;
  if (log.empty()) {
    std::string templ = (fs::path(opt.tmp_parent) / "gyro-bench-log.XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) {
      std::perror("gyro-bench-log: mkdtemp");
      return 1;
    }
    dir = templ;
    log = dir / "bench.csv";
    std::printf("writing %llu rows to %s ...\n", static_cast<unsigned long long>(opt.rows), log.c_str());
    std::fflush(stdout);
    const auto start = Clock::now();
    const bool ok = generate(log, opt.rows);
    const double s = seconds_since(start);
    if (!ok) {
      fs::remove_all(dir);
      return 1;
    }
    std::printf("written in %.2f s with gyro::LogWriter (%.0f MB/s)\n", s,
                static_cast<double>(fs::file_size(log)) / 1e6 / s);
  }
  std::error_code ec;
  const auto size = fs::file_size(log, ec);
  if (ec) {
    std::fprintf(stderr, "gyro-bench-log: %s: %s\n", log.c_str(), ec.message().c_str());
    return 1;
  }
  const double bytes = static_cast<double>(size);
  std::printf("log: %.1f MB (%llu bytes), passes of each kind: %d\n", bytes / 1e6,
              static_cast<unsigned long long>(size), opt.repeat);

  std::vector<Pass> raw, read, fit;
  bool ok = true;
  for (int i = 0; i < opt.repeat && ok; ++i) {
    raw.push_back(time_raw(log));
    read.push_back(time_read(log, false));
    fit.push_back(time_read(log, true));
    ok = raw.back().ok && read.back().ok && fit.back().ok;
  }
  if (ok) {
    std::printf("pass       best wall, MB/s, rows/s | median wall, MB/s | best CPU time, MB/s\n");
    report("raw read", raw, bytes);
    report("read", read, bytes);
    report("read+fit", fit, bytes);
    std::printf("rows: %llu, fitted slope %.6f deg/s (generated with 0.0033)\n",
                static_cast<unsigned long long>(fit.front().rows), fit.front().checksum);
  }
  const double rss = peak_rss_mib();
  double best_read = read.empty() ? 0.0 : read.front().seconds;
  double best_read_cpu = read.empty() ? 0.0 : read.front().cpu;
  for (const Pass& p : read) {
    best_read = std::min(best_read, p.seconds);
    best_read_cpu = std::min(best_read_cpu, p.cpu);
  }
  std::printf("peak resident memory: %.1f MiB (ru_maxrss)\n", rss);
  if (ok) {
    const double wall_mbs = bytes / 1e6 / best_read;
    const double cpu_mbs = bytes / 1e6 / best_read_cpu;
    std::printf("targets: parse >= 1000 MB/s: %s by wall time (%.0f), %s by CPU time (%.0f); "
                "resident <= 64 MiB: %s\n",
                wall_mbs >= 1000.0 ? "met" : "NOT met", wall_mbs, cpu_mbs >= 1000.0 ? "met" : "NOT met", cpu_mbs,
                rss <= 64.0 ? "met" : "NOT met");
  }
  if (!dir.empty()) {
    if (opt.keep) {
      std::printf("kept %s\n", log.c_str());
    } else {
      fs::remove_all(dir, ec);
    }
  }
  return ok ? 0 : 1;
}
