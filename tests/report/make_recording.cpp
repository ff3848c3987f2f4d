// make_recording: a still gyro's recording as another logger would write
// it, for gyro-report allan's process tests (check_logger_shapes.py). The
// rate comes from libgyro's sensor model (gyro/sensor_model.h), seeded, on
// its fine base step (the model's internal tick, 125 us); the logger reads
// the model's output at its own times, in one of these shapes:
//   regular   every 1/--rate s
//   jitter    each step 1/--rate times (1 +- --jitter), uniform
//   bursts    a PC program reading over USB: bursts of 3..6 reads 2 ms
//             (+-0.1 ms) apart, then a pause of 20..50 ms, or (22 % of the
//             pauses) 50 ms plus an exponential tail of mean 37 ms, at most
//             0.5 s
//   drops     regular, but --drops runs of --drop-length reads lost (evenly
//             spread; the sensor goes on)
//   backstep  regular, but the clock steps back by --backstep-s once, in
//             the middle of the file
// and writes the rows: a comment line, a header row (--time-column, then
// --columns), one row per read. The logger's clock counts whole microseconds
// from --epoch (in --time-unit).
//
//   make_recording --out F.csv --shape bursts --seconds 655 --delimiter ';'
//                  --time-unit ms --epoch 1700000000000 --columns gx,gy,gz
//                  --rate-unit lsb:131 --seed 7
//
// It prints one line: the rows written and, for backstep, the line (1-based,
// as gyro-report counts) whose time is earlier than the one before.
//
// --imu-stream instead writes what 'gyro-capture stream --channels
// gx,gy,gz,ax,ay,az' records (gyro/imu_log.h: the magic line, interval_us =
// 1e6 / --rate, seq,t_s,gx_dps,...,az_g), regular reads of the model's gyro
// and accelerometer (--accel-noise-density, --accel-random-walk, ...).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "gyro/sensor_model.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Unit {
  std::int64_t us_per_unit = 1;  // 0: the unit is finer than the clock (ns)
  int decimals = 0;              // digits after the point (the clock's 1 us)
};

bool parse_time_unit(const std::string& s, Unit& u) {
  if (s == "s")
    u = {1'000'000, 6};
  else if (s == "ms")
    u = {1'000, 3};
  else if (s == "us")
    u = {1, 0};
  else if (s == "ns")
    u = {0, 0};
  else
    return false;
  return true;
}

// The time field: epoch + t_us in the unit, exactly (integers only).
std::string time_field(std::int64_t epoch, std::int64_t t_us, const Unit& u) {
  if (u.us_per_unit == 0) return std::to_string(epoch + t_us * 1000);
  if (u.decimals == 0) return std::to_string(epoch + t_us);
  const std::int64_t whole = epoch + t_us / u.us_per_unit;
  const std::int64_t frac = t_us % u.us_per_unit;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%lld.%0*lld", static_cast<long long>(whole), u.decimals,
                static_cast<long long>(frac));
  return buf;
}

// The logger's read times, us, from 0, below `seconds`.
std::vector<std::int64_t> read_times(const std::string& shape, double seconds, double rate_hz, double jitter,
                                     gyro::Rng& rng) {
  const auto end_us = static_cast<std::int64_t>(std::llround(seconds * 1e6));
  const double step_us = 1e6 / rate_hz;
  std::vector<std::int64_t> t;
  if (shape == "bursts") {
    double now = 0.0;
    t.push_back(0);
    while (true) {
      const int burst = 3 + static_cast<int>(rng.uniform() * 4.0);
      for (int i = 0; i < burst; ++i) {
        now += 2000.0 + 200.0 * (rng.uniform() - 0.5);
        t.push_back(std::llround(now));
      }
      if (rng.uniform() < 0.04 / 0.18) {
        const double tail = -37'000.0 * std::log(1.0 - rng.uniform());
        now += std::fmin(500'000.0, 50'000.0 + tail);
      } else {
        now += 20'000.0 + 30'000.0 * rng.uniform();
      }
      if (now >= static_cast<double>(end_us)) break;
      t.push_back(std::llround(now));
    }
    while (!t.empty() && t.back() >= end_us) t.pop_back();
    return t;
  }
  double now = 0.0;
  while (now < static_cast<double>(end_us)) {
    t.push_back(std::llround(now));
    now += shape == "jitter" ? step_us * (1.0 + jitter * (2.0 * rng.uniform() - 1.0)) : step_us;
  }
  return t;
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// The IMU stream of the model read every 1/rate_hz s for `seconds`.
int write_imu_stream(const std::string& out, const gyro::SensorConfig& config, std::uint64_t seed, int dlpf,
                     double seconds, double rate_hz) {
  const auto step_us = static_cast<std::uint64_t>(std::llround(1e6 / rate_hz));
  const auto rows = static_cast<std::uint64_t>(std::llround(seconds * rate_hz));
  gyro::SensorModel sensor(config, seed);
  sensor.set_dlpf(static_cast<std::uint8_t>(dlpf));
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "make_recording: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(
      f,
      "# gyro-drift imu stream v1\n# interval_us: %llu\n# channels: gx,gy,gz,ax,ay,az\n"
      "# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\n# source: make_recording, seed "
      "%llu\nseq,t_s,gx_dps,gy_dps,gz_dps,ax_g,ay_g,az_g\n",
      static_cast<unsigned long long>(step_us), static_cast<unsigned long long>(seed));
  for (std::uint64_t k = 0; k < rows; ++k) {
    sensor.advance_to_ns(k * step_us * 1000u);
    std::fprintf(f, "%llu,%.6f", static_cast<unsigned long long>(k), static_cast<double>(k * step_us) * 1e-6);
    for (int a = 0; a < 3; ++a) std::fprintf(f, ",%.9g", sensor.measured_dps(a));
    for (int a = 0; a < 3; ++a) std::fprintf(f, ",%.9g", sensor.draw_accel_g(a));
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) {
    std::fprintf(stderr, "make_recording: cannot write %s\n", out.c_str());
    return 1;
  }
  std::printf("make_recording: %llu rows\n", static_cast<unsigned long long>(rows));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, shape = "regular", delimiter = ",", rate_unit = "deg/s", time_unit = "s";
  std::string columns = "gx", time_column = "t";
  double seconds = 300.0, rate_hz = 200.0, jitter = 0.2, backstep_s = 0.05;
  long long epoch = 0;
  int drops = 3, drop_length = 40;
  std::uint64_t seed = 1;
  int dlpf = 7;
  bool imu_stream = false;
  gyro::SensorConfig config;
  CLI::App app{"make_recording: a still gyro (libgyro's sensor model) as another logger writes it"};
  app.add_option("--out", out, "the file to write")->required();
  app.add_option("--shape", shape, "regular, jitter, bursts, drops or backstep")
      ->check(CLI::IsMember({"regular", "jitter", "bursts", "drops", "backstep"}));
  app.add_option("--delimiter", delimiter, "',', ';', 'tab' or 'space'")
      ->check(CLI::IsMember({",", ";", "tab", "space"}));
  app.add_option("--rate-unit", rate_unit, "deg/s, rad/s or lsb:SCALE (LSB per deg/s; the counts rounded)");
  app.add_option("--time-unit", time_unit, "s, ms, us or ns");
  app.add_option("--epoch", epoch, "what the logger's clock reads at the first row, in --time-unit");
  app.add_option("--columns", columns, "the rate columns, any of gx, gy, gz (the model's axes X, Y, Z)");
  app.add_option("--time-column", time_column, "the time column's name");
  app.add_option("--seconds", seconds, "the recording's length, s")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate_hz, "the nominal read rate, Hz (not for bursts)")->check(CLI::PositiveNumber);
  app.add_option("--jitter", jitter, "jitter: each step's largest relative deviation")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--drops", drops, "drops: the runs of lost reads")->check(CLI::NonNegativeNumber);
  app.add_option("--drop-length", drop_length, "drops: the reads lost in each run")
      ->check(CLI::PositiveNumber);
  app.add_option("--backstep-s", backstep_s, "backstep: how far the clock steps back, s")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "the sensor's seed (the logger's timing draws from seed + 1)");
  app.add_option("--noise-density", config.noise_density_dps_rthz, "white rate noise, deg/s/sqrt(Hz)");
  app.add_option("--bias-instability", config.bias_instability_dps,
                 "Gauss-Markov bias instability sd, deg/s");
  app.add_option("--rate-random-walk", config.rate_random_walk_dps_rts, "rate random walk, deg/s/sqrt(s)");
  app.add_option("--dlpf", dlpf, "DLPF_CFG 0..7 (7: 3600 Hz, reads 1 ms apart independent)")
      ->check(CLI::Range(0, 7));
  app.add_flag("--imu-stream", imu_stream,
               "write an IMU stream of every gyro and accelerometer axis instead");
  app.add_option("--accel-noise-density", config.accel_noise_density_g_rthz,
                 "accelerometer white noise, g/sqrt(Hz)");
  app.add_option("--accel-bias-instability", config.accel_bias_instability_g,
                 "accelerometer Gauss-Markov bias sd, g");
  app.add_option("--accel-random-walk", config.accel_random_walk_g_rts,
                 "accelerometer bias random walk, g/sqrt(s)");
  CLI11_PARSE(app, argc, argv);
  if (imu_stream) return write_imu_stream(out, config, seed, dlpf, seconds, rate_hz);

  Unit unit;
  if (!parse_time_unit(time_unit, unit)) {
    std::fprintf(stderr, "make_recording: --time-unit: expected s, ms, us or ns, got '%s'\n",
                 time_unit.c_str());
    return 2;
  }
  double scale = 1.0;  // deg/s -> the unit
  bool counts = false;
  if (rate_unit == "rad/s") {
    scale = kPi / 180.0;
  } else if (rate_unit.rfind("lsb:", 0) == 0) {
    scale = std::strtod(rate_unit.c_str() + 4, nullptr);
    counts = true;
    if (!(scale > 0.0)) {
      std::fprintf(stderr, "make_recording: --rate-unit lsb:SCALE needs SCALE > 0\n");
      return 2;
    }
  } else if (rate_unit != "deg/s") {
    std::fprintf(stderr, "make_recording: --rate-unit: expected deg/s, rad/s or lsb:SCALE\n");
    return 2;
  }
  std::vector<int> axes;
  const auto names = split_names(columns);
  for (const std::string& n : names) {
    if (n != "gx" && n != "gy" && n != "gz") {
      std::fprintf(stderr, "make_recording: --columns: '%s' is not gx, gy or gz\n", n.c_str());
      return 2;
    }
    axes.push_back(n[1] - 'x');
  }
  const std::string sep = delimiter == "tab" ? "\t" : delimiter == "space" ? " " : delimiter;

  gyro::Rng timing(seed + 1);
  std::vector<std::int64_t> t = read_times(shape, seconds, rate_hz, jitter, timing);
  std::vector<bool> keep(t.size(), true);
  if (shape == "drops" && drops > 0) {
    for (int d = 1; d <= drops; ++d) {
      const std::size_t first = t.size() * static_cast<std::size_t>(d) / static_cast<std::size_t>(drops + 1);
      for (std::size_t i = first; i < first + static_cast<std::size_t>(drop_length) && i < t.size(); ++i)
        keep[i] = false;
    }
  }
  // backstep: from the middle read on, the clock reads backstep_s less.
  const std::size_t back_at = shape == "backstep" ? t.size() / 2 : t.size();
  const auto back_us = static_cast<std::int64_t>(std::llround(backstep_s * 1e6));

  gyro::SensorModel sensor(config, seed);
  sensor.set_dlpf(static_cast<std::uint8_t>(dlpf));
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "make_recording: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(f, "# make_recording: shape %s, seed %llu\n%s", shape.c_str(),
               static_cast<unsigned long long>(seed), time_column.c_str());
  for (const std::string& n : names) std::fprintf(f, "%s%s", sep.c_str(), n.c_str());
  std::fprintf(f, "\n");
  std::size_t rows = 0, back_line = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    sensor.advance_to_ns(static_cast<std::uint64_t>(t[i]) * 1000u);  // the sensor runs on when a read is lost
    if (!keep[i]) continue;
    const std::int64_t clock = i >= back_at ? t[i] - back_us : t[i];
    if (i == back_at) back_line = rows + 3;  // the comment, the header, then the rows before
    std::fprintf(f, "%s", time_field(epoch, clock, unit).c_str());
    for (int a : axes) {
      const double v = sensor.measured_dps(a) * scale;
      if (counts)
        std::fprintf(f, "%s%lld", sep.c_str(), static_cast<long long>(std::llround(v)));
      else
        std::fprintf(f, "%s%.10g", sep.c_str(), v);
    }
    std::fprintf(f, "\n");
    ++rows;
  }
  if (std::fclose(f) != 0) {
    std::fprintf(stderr, "make_recording: cannot write %s\n", out.c_str());
    return 1;
  }
  std::printf("make_recording: %zu rows", rows);
  if (back_line) std::printf(", backstep at line %zu", back_line);
  std::printf("\n");
  return 0;
}
