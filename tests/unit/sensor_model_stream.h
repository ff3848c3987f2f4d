// sensor_model_stream.h: the default sensor model (gyro/sensor_model.h) read
// as a stream reads it, for the suites that fit its Allan curve.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gyro/sensor_model.h"

namespace gyro_test {

/// `seconds` of the default sensor model's Z axis read every tau0 through DLPF_CFG `cfg`.
inline std::vector<double> model_stream(std::uint8_t cfg, double tau0, double seconds, std::uint64_t seed) {
  gyro::SensorModel s(gyro::SensorConfig{}, seed);
  s.set_dlpf(cfg);
  const auto n = static_cast<std::size_t>(seconds / tau0);
  const auto step_ns = static_cast<std::uint64_t>(std::llround(tau0 * 1e9));
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.advance_to_ns((i + 1) * step_ns);
    out[i] = s.measured_dps(2);
  }
  return out;
}

}  // namespace gyro_test
