// allan_testdata.h: the deterministic test-data generator shared by
// test_allan.cpp, test_noise_terms.cpp and tests/fixtures/allan/make_reference.py
// (which repeats it bit for bit in Python, so the fixtures hold only reference
// results, not data). splitmix64 + Box-Muller: simple, seeded, identical on
// every standard library. Test data only; the sensor's noise model is
// gyro/sensor_model.h.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace gyro::testdata {

class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1).
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1p-53; }
  /// Standard normal (Box-Muller, the sine half dropped, as the Python twin).
  double normal() {
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

/// make_reference.py's rate_series: 1.1 deg/s + white (sd `white` per
/// sample) + a random walk of the rate (increment sd `walk` per sample).
inline std::vector<double> rate_series(std::size_t n, std::uint64_t seed, double white, double walk) {
  SplitMix g(seed);
  std::vector<double> out;
  out.reserve(n);
  double rw = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = g.normal();
    const double v = g.normal();
    out.push_back(1.1 + white * w + rw);
    rw += walk * v;
  }
  return out;
}

/// make_reference.py's angle_series: white angle noise (sd `white_angle`, deg)
/// on the integral of a white rate (sd `white_rate` per sample).
inline std::vector<double> angle_series(std::size_t n, std::uint64_t seed, double white_angle,
                                        double white_rate, double tau0) {
  SplitMix g(seed);
  std::vector<double> out;
  out.reserve(n);
  double integral = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = g.normal();
    const double r = g.normal();
    out.push_back(white_angle * a + integral);
    integral += white_rate * r * tau0;
  }
  return out;
}

}  // namespace gyro::testdata
