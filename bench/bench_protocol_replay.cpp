// gyro-bench-protocol-replay: the paper's protocol replayed on an hour of a
// still sensor at 1 kHz (3.6e6 slots), the paper's five N, 4000 readings
// 15 ms apart, calibration samples 5 ms apart (gyro::replay_protocol, what
// `gyro-report replay-protocol` runs after reading the file). The
// target: the whole replay in under a second. bench/protocol_replay.md
// records the numbers.
//
//   gyro-bench-protocol-replay [--seconds S] [--repeat K] [--overlap none|half] [--frame extended|paper]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gyro/protocol_replay.h"
#include "gyro/sensor_model.h"

int main(int argc, char** argv) {
  double seconds = 3600;
  int repeat = 3;
  gyro::ReplayProtocol protocol;  // the paper's: N 10, 50, 100, 500, 1000
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--seconds" && more) {
      seconds = std::stod(argv[++i]);
    } else if (a == "--repeat" && more) {
      repeat = std::stoi(argv[++i]);
    } else if (a == "--overlap" && more) {
      protocol.overlap =
          std::strcmp(argv[++i], "half") == 0 ? gyro::ReplayOverlap::half : gyro::ReplayOverlap::none;
    } else if (a == "--frame" && more) {
      protocol.yaw =
          std::strcmp(argv[++i], "paper") == 0 ? gyro::ReplayYaw::binary16 : gyro::ReplayYaw::micro_degrees;
    } else {
      std::fprintf(stderr,
                   "usage: gyro-bench-protocol-replay [--seconds S] [--repeat K] [--overlap none|half] "
                   "[--frame extended|paper]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  // A still sensor: 147 LSB of bias and the datasheet's white noise at 1 kHz.
  const auto slots = static_cast<std::size_t>(seconds * 1000.0);
  gyro::Rng rng(2026);
  gyro::RateSeries s;
  s.source = "generated";
  s.step_us = 1000;
  s.raw_lsb.resize(slots);
  s.missing.assign(slots, 0);
  const double sd_lsb = 0.005 / std::sqrt(0.001) * 131.0;
  for (auto& v : s.raw_lsb) v = static_cast<std::int16_t>(std::lround(147.0 + sd_lsb * rng.normal()));

  double best = 1e300;
  std::size_t runs = 0;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = gyro::replay_protocol(std::span<const gyro::RateSeries>(&s, 1), protocol);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r) {
      std::fprintf(stderr, "replay failed: %s\n", r.error().message.c_str());
      return 1;
    }
    runs = 0;
    for (const auto& c : r->conditions) runs += c.runs.size();
    best = dt < best ? dt : best;
    std::printf("pass %d: %.3f s\n", k + 1, dt);
  }
  std::printf("%zu slots (%.0f s at 1 kHz), %zu N, %zu runs: best %.3f s, %.1f Mslot-N/s\n", slots, seconds,
              protocol.samples.size(), runs, best,
              static_cast<double>(slots) * static_cast<double>(protocol.samples.size()) / best / 1e6);
  return 0;
}
