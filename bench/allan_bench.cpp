// gyro-bench-allan: overlapping Allan deviation at octave and 20-per-decade
// taus on 10^7 rate samples, and the least-squares fit of 10^7 points; peak
// memory against the input's size. bench/peers_allan.py runs the same data
// through allantools, scipy and numpy and prints the ratios; bench/allan.md
// records the numbers.
//
//   gyro-bench-allan [--samples N] [--data FILE] [--write FILE]
//   --data FILE   read the rate series (raw little-endian float64) instead of generating it
//   --write FILE  write the generated series there and exit (for the peers)
//   --what adev-octave|adev-decade|fit|all   run one part only (default all)
//   --threads T   the ADEV's AllanOptions::threads (default 0: one per hardware thread)
//   --input in-place|const   the ADEV through allan_from_rate_in_place (the buffer
//                 becomes the angle; default) or allan_from_rate (const input,
//                 straight from the rate)
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "gyro/allan.h"
#include "gyro/fit.h"
#include "gyro/sensor_model.h"

namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

std::vector<double> generate(std::size_t n) {
  gyro::Rng rng(2026);
  std::vector<double> v(n);
  for (auto& x : v) x = 1.122 + 0.07 * rng.normal();
  return v;
}

bool read_raw(const std::string& path, std::vector<double>& v) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const auto bytes = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::vector<unsigned char> buf(1 << 20);
  v.clear();
  v.reserve(bytes / 8);
  while (in) {
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i + 8 <= got; i += 8) {
      std::uint64_t bits = 0;
      for (int b = 7; b >= 0; --b) bits = (bits << 8) | buf[i + static_cast<std::size_t>(b)];
      double d;
      std::memcpy(&d, &bits, sizeof d);
      v.push_back(d);
    }
  }
  return true;
}

bool write_raw(const std::string& path, const std::vector<double>& v) {
  std::ofstream out(path, std::ios::binary);
  std::vector<unsigned char> buf;
  buf.reserve(8 * v.size());
  for (double d : v) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    for (int b = 0; b < 8; ++b) buf.push_back(static_cast<unsigned char>(bits >> (8 * b)));
  }
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec) + static_cast<double>(u.ru_utime.tv_usec) * 1e-6 +
         static_cast<double>(u.ru_stime.tv_sec) + static_cast<double>(u.ru_stime.tv_usec) * 1e-6;
}

/// Wall-clock seconds of f(); the CPU seconds (user + system) go to *cpu:
/// on a shared machine the CPU time is the steadier measure.
template <typename F>
double seconds(F&& f, double* cpu) {
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  *cpu = cpu_seconds() - c0;
  return wall;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 10'000'000;
  std::string data, write, what = "all";
  unsigned threads = 0;
  bool const_input = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : std::string(); };
    if (a == "--samples")
      n = std::stoull(next());
    else if (a == "--data")
      data = next();
    else if (a == "--write")
      write = next();
    else if (a == "--what")
      what = next();
    else if (a == "--threads")
      threads = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--input" && i + 1 < argc &&
             (std::string(argv[i + 1]) == "in-place" || std::string(argv[i + 1]) == "const"))
      const_input = next() == "const";
    else {
      std::fprintf(
          stderr,
          "usage: gyro-bench-allan [--samples N] [--data FILE] [--write FILE] [--what PART] [--threads T]\n"
          "                         [--input in-place|const]\n");
      return 2;
    }
  }
  std::vector<double> rate;
  // The in-place ADEV consumes the series: load() gives it back.
  auto load = [&]() {
    if (data.empty()) {
      rate = generate(n);
      return true;
    }
    return read_raw(data, rate);
  };
  if (!load()) {
    std::fprintf(stderr, "cannot read %s\n", data.c_str());
    return 1;
  }
  n = rate.size();
  if (!write.empty()) return write_raw(write, rate) ? 0 : 1;
  const double input_mib = static_cast<double>(n) * 8.0 / (1024.0 * 1024.0);
  const double tau0 = 0.005;
  std::printf("samples=%zu input_mib=%.1f\n", n, input_mib);

  auto run_adev = [&](gyro::TauSpacing spacing, const char* name) {
    gyro::AllanOptions o;
    o.spacing = spacing;
    o.max_m_fraction = 0.5;  // allantools computes up to m < n; we stop at the estimator's limit
    o.threads = threads;
    std::size_t points = 0;
    bool ok = false;
    double cpu = 0;
    const double s = seconds(
        [&] {
          // In place, the buffer becomes the angle; const, it is only read.
          auto c = const_input ? gyro::allan_from_rate(std::span<const double>(rate), tau0, o)
                               : gyro::allan_from_rate_in_place(rate, tau0, o);
          ok = static_cast<bool>(c);
          if (ok) points = c->points.size();
        },
        &cpu);
    if (!ok) return 1;
    std::printf("%s seconds=%.4f cpu_seconds=%.4f taus=%zu threads=%u input=%s peak_rss_mib=%.1f\n", name, s,
                cpu, points, threads, const_input ? "const" : "in-place", peak_rss_mib());
    return 0;
  };
  if (what == "adev-octave" || what == "all")
    if (run_adev(gyro::TauSpacing::octave, "adev_octave") != 0) return 1;
  if (what == "all" && !load()) return 1;
  if (what == "adev-decade" || what == "all")
    if (run_adev(gyro::TauSpacing::per_decade, "adev_20_per_decade") != 0) return 1;
  if (what == "all" && !load()) return 1;
  if (what == "fit" || what == "all") {
    // y = the series, t = i * tau0 (the peers fit the same pair).
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * tau0;
    double slope = 0, cpu = 0;
    const double s = seconds(
        [&] {
          auto f = gyro::fit_line(t, rate);
          if (f) slope = f->slope;
        },
        &cpu);
    std::printf("fit seconds=%.4f cpu_seconds=%.4f slope=%.3e peak_rss_mib=%.1f\n", s, cpu, slope,
                peak_rss_mib());
  }
  std::printf("peak_rss_mib=%.1f ratio_to_input=%.2f\n", peak_rss_mib(), peak_rss_mib() / input_mib);
  return 0;
}
