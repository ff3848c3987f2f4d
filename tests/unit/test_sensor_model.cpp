// Tests of gyro/sensor_model.h: the generator, the deterministic log/exp and
// the statistics of the sensor physics (white noise at the DLPF bandwidth,
// bias instability, random walk, temperature, rotation, reproducibility).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "gyro/sensor_model.h"

namespace {

struct Moments {
  double mean = 0.0;
  double sd = 0.0;
};

Moments moments(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

gyro::SensorConfig white_only() {
  gyro::SensorConfig c;
  c.bias_instability_dps = 0.0;
  c.rate_random_walk_dps_rts = 0.0;
  return c;
}

}  // namespace

TEST(SensorModel, Splitmix64MatchesPublishedSequence) {
  // Setup: the reference sequence for seed 1234567 (Vigna's splitmix64, as
  // published on Rosetta Code's "Pseudo-random numbers/Splitmix64").
  std::uint64_t state = 1234567;
  const std::uint64_t expected[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                                    4593380528125082431ull, 16408922859458223821ull};
  // Act / check
  for (std::uint64_t e : expected) EXPECT_EQ(gyro::Rng::splitmix64(state), e);
}

TEST(SensorModel, RngIsReproducibleBySeed) {
  gyro::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    if (x != c.next_u64()) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(SensorModel, UniformAndNormalHaveTheRightMoments) {
  gyro::Rng rng(7);
  const int n = 200000;
  std::vector<double> u, z;
  int tails = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    u.push_back(x);
    const double y = rng.normal();
    z.push_back(y);
    if (std::fabs(y) > 1.959964) ++tails;
  }
  const Moments mu = moments(u), mz = moments(z);
  EXPECT_NEAR(mu.mean, 0.5, 5 * 0.2887 / std::sqrt(n));
  EXPECT_NEAR(mz.mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(mz.sd, 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(tails) / n, 0.05, 0.003);
}

TEST(SensorModel, DeterministicLogAndExpMatchTheLibrary) {
  for (double x = 1e-300; x < 1e300; x *= 1.7) {
    EXPECT_NEAR(gyro::det_log(x), std::log(x), 4e-16 * std::fabs(std::log(x)) + 1e-300) << x;
  }
  for (double x = -700; x < 700; x += 0.37) {
    EXPECT_NEAR(gyro::det_exp(x), std::exp(x), 4e-15 * std::exp(x)) << x;
  }
  EXPECT_EQ(gyro::det_exp(0.0), 1.0);
  EXPECT_EQ(gyro::det_log(1.0), 0.0);
  EXPECT_TRUE(std::isnan(gyro::det_log(-1.0)));
  EXPECT_TRUE(std::isinf(gyro::det_log(0.0)));
  EXPECT_EQ(gyro::det_exp(-1000.0), 0.0);
}

TEST(SensorModel, WhiteNoiseSdIsDensityTimesSqrtBandwidth) {
  // Setup: no slow processes; samples far apart compared with the filter's
  // time constant, so they are independent.
  for (std::uint8_t cfg : {std::uint8_t{0}, std::uint8_t{3}}) {
    gyro::SensorModel s(white_only(), 11);
    s.set_dlpf(cfg);
    const double bw = gyro::dlpf_bandwidth_hz(cfg);
    const std::uint64_t step_ns = cfg == 0 ? 5'000'000 : 25'000'000;  // >= 4 filter time constants
    std::vector<double> z;
    // Act
    for (int i = 1; i <= 5000; ++i) {
      s.advance_to_ns(static_cast<std::uint64_t>(i) * step_ns);
      z.push_back(s.measured_dps(2));
    }
    // Check: sd = 0.005 * sqrt(2 B) within 4 % (SE of an sd with n = 5000 is 1 %).
    const Moments m = moments(z);
    const double expected_sd = 0.005 * std::sqrt(2.0 * bw);
    EXPECT_DOUBLE_EQ(gyro::white_sd_dps(0.005, cfg), expected_sd);
    EXPECT_NEAR(m.sd, expected_sd, 0.04 * expected_sd) << "DLPF_CFG " << int(cfg);
    EXPECT_NEAR(m.mean, 1.122, 5 * expected_sd / 100.0) << "DLPF_CFG " << int(cfg);
  }
}

TEST(SensorModel, IntegratedWhiteNoiseIsAnAngleRandomWalkOfTheDensity) {
  // Var(angle after t) = density^2 t, whatever the DLPF (docs/design.md, "The
  // noise of one sample").
  for (std::uint8_t cfg : {std::uint8_t{0}, std::uint8_t{2}}) {
    std::vector<double> angle;
    for (std::uint64_t seed = 1; seed <= 150; ++seed) {
      gyro::SensorModel s(white_only(), seed);
      s.set_dlpf(cfg);
      double a = 0.0;
      for (std::uint64_t k = 1; k <= 4000; ++k) {  // 0.5 s
        s.advance_to_ns(k * gyro::SensorModel::kTickNs);
        a += (s.measured_dps(2) - 1.122) * 125e-6;
      }
      angle.push_back(a);
    }
    // Check: sd = 0.005 sqrt(0.5) deg within 20 % (SE of the sd with n = 150 is 6 %).
    const double expected = 0.005 * std::sqrt(0.5);
    EXPECT_NEAR(moments(angle).sd, expected, 0.2 * expected) << "DLPF_CFG " << int(cfg);
  }
}

TEST(SensorModel, FilterLimitsTheBandwidth) {
  // Consecutive 125 us steps at DLPF 6 (5 Hz) are almost equal; at DLPF 7
  // (3600 Hz) they are nearly independent.
  auto lag1_corr = [](std::uint8_t cfg) {
    gyro::SensorModel s(white_only(), 5);
    s.set_dlpf(cfg);
    std::vector<double> v;
    for (int i = 1; i <= 20000; ++i) {
      s.advance_to_ns(static_cast<std::uint64_t>(i) * gyro::SensorModel::kTickNs);
      v.push_back(s.measured_dps(0));
    }
    const Moments m = moments(v);
    double c = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) c += (v[i] - m.mean) * (v[i - 1] - m.mean);
    return c / (static_cast<double>(v.size() - 1) * m.sd * m.sd);
  };
  EXPECT_GT(lag1_corr(6), 0.99);
  EXPECT_LT(lag1_corr(7), 0.2);
}

TEST(SensorModel, SameSeedSameSensorDifferentSeedDifferent) {
  gyro::SensorModel a(gyro::SensorConfig{}, 99), b(gyro::SensorConfig{}, 99), c(gyro::SensorConfig{}, 100);
  bool differs = false;
  for (int i = 1; i <= 2000; ++i) {
    const auto t = static_cast<std::uint64_t>(i) * 1'000'000u;
    a.advance_to_ns(t);
    b.advance_to_ns(t);
    c.advance_to_ns(t);
    ASSERT_EQ(a.measured_dps(2), b.measured_dps(2)) << i;
    if (a.measured_dps(2) != c.measured_dps(2)) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(SensorModel, BiasInstabilityHasItsConfiguredSpread) {
  gyro::SensorConfig c;
  c.noise_density_dps_rthz = 0.0;
  c.rate_random_walk_dps_rts = 0.0;
  c.bias_instability_dps = 0.01;
  c.bias_tau_s = 0.05;
  gyro::SensorModel s(c, 3);
  std::vector<double> b;
  for (int i = 1; i <= 2000; ++i) {  // 0.25 s apart: 5 tau, independent
    s.advance_to_ns(static_cast<std::uint64_t>(i) * 250'000'000u);
    b.push_back(s.bias_dps(2) - 1.122);
  }
  const Moments m = moments(b);
  EXPECT_NEAR(m.sd, 0.01, 0.001);
  EXPECT_NEAR(m.mean, 0.0, 5 * 0.01 / std::sqrt(2000.0));
}

// The accelerometer's bias instability: off by default without a single
// draw (every seed's streams as before), on it moves the mean of the
// readings with its configured spread and correlation time.
TEST(SensorModel, AccelBiasInstabilityOffDrawsNothing) {
  gyro::SensorConfig other;
  other.accel_bias_tau_s = 5.0;  // irrelevant while the instability is 0
  gyro::SensorModel a(gyro::SensorConfig{}, 11), b(other, 11);
  a.set_dlpf(2);
  b.set_dlpf(2);
  for (int k = 1; k <= 2000; ++k) {
    a.advance_to_ns(static_cast<std::uint64_t>(k) * 1'000'000u);
    b.advance_to_ns(static_cast<std::uint64_t>(k) * 1'000'000u);
    ASSERT_EQ(a.measured_dps(2), b.measured_dps(2)) << k;
    ASSERT_EQ(a.draw_accel_g(2), b.draw_accel_g(2)) << k;
  }
}

TEST(SensorModel, AccelBiasInstabilityHasItsConfiguredSpread) {
  gyro::SensorConfig c = white_only();
  c.accel_noise_density_g_rthz = 0.0;  // the instability alone
  c.accel_bias_instability_g = 0.002;
  c.accel_bias_tau_s = 0.2;
  std::vector<double> values, steps;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    gyro::SensorModel n(c, seed);
    n.set_dlpf(2);                   // 1 kHz internal steps
    for (int k = 1; k <= 50; ++k) {  // 1 s apart: five correlation times
      n.advance_to(1.0 * k);
      const double x = n.draw_accel_g(0);
      values.push_back(x);
      n.advance_to(1.0 * k + 0.02);  // two slow ticks later: nearly the same
      steps.push_back(n.draw_accel_g(0) - x);
    }
  }
  const Moments m = moments(values);
  EXPECT_NEAR(m.mean, 0.0, 0.0003);
  EXPECT_NEAR(m.sd, 0.002, 0.0002);
  // Over 20 ms: sd * sqrt(2 (1 - exp(-0.02 / 0.2))) = 0.00087 g.
  const double want = 0.002 * std::sqrt(2.0 * (1.0 - std::exp(-0.1)));
  EXPECT_NEAR(moments(steps).sd, want, 0.1 * want);
}

// The accelerometer's white noise goes through the DLPF as the gyro's: the
// mean of a second of samples has sd density / sqrt(1 s) whatever the read
// rate well above the DLPF's bandwidth (a fresh independent draw per sample,
// as before, read 0.44 times the density at 1 kHz with the 98 Hz DLPF;
// slower reads alias the noise above their Nyquist frequency, as the real
// part's do: 1.14 times the density at 5 ms).
TEST(SensorModel, AccelNoiseDensityHoldsAtFastReadRates) {
  gyro::SensorConfig c = white_only();
  c.accel_noise_density_g_rthz = 400e-6;
  for (const std::uint64_t step_us : {1000u, 2000u}) {
    gyro::SensorModel n(c, 3);
    n.set_dlpf(2);
    std::vector<double> means;
    const std::uint64_t per_block = 1'000'000u / step_us;
    std::uint64_t t_us = 0;
    for (int b = 0; b < 400; ++b) {
      double sum = 0;
      for (std::uint64_t k = 0; k < per_block; ++k) {
        t_us += step_us;
        n.advance_to_ns(t_us * 1000u);
        sum += n.draw_accel_g(1);
      }
      means.push_back(sum / static_cast<double>(per_block));
    }
    EXPECT_NEAR(moments(means).sd, 400e-6, 40e-6) << step_us;
  }
}

TEST(SensorModel, AccelRandomWalkGrowsWithSqrtTime) {
  gyro::SensorConfig c = white_only();
  c.accel_noise_density_g_rthz = 0.0;
  c.accel_random_walk_g_rts = 2e-5;
  gyro::SensorModel n(c, 9);
  n.set_dlpf(2);
  std::vector<double> steps;
  double last = n.draw_accel_g(0);
  for (int k = 1; k <= 2000; ++k) {
    n.advance_to(1.0 * k);
    const double x = n.draw_accel_g(0);
    steps.push_back(x - last);
    last = x;
  }
  EXPECT_NEAR(moments(steps).sd, 2e-5, 2e-6);
}

TEST(SensorModel, RateRandomWalkGrowsWithSqrtTime) {
  gyro::SensorConfig c;
  c.noise_density_dps_rthz = 0.0;
  c.bias_instability_dps = 0.0;
  c.rate_random_walk_dps_rts = 1e-3;
  std::vector<double> end;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    gyro::SensorModel s(c, seed);
    s.advance_to(1.0);
    end.push_back(s.bias_dps(2) - 1.122);
  }
  // Check: sd = K sqrt(t) = 1e-3 within 20 % (SE 5 %).
  EXPECT_NEAR(moments(end).sd, 1e-3, 0.2e-3);
}

TEST(SensorModel, TemperatureWarmUpMovesTheBias) {
  gyro::SensorConfig c = white_only();
  c.noise_density_dps_rthz = 0.0;
  c.temp_start_c = 35.0;
  c.temp_ambient_c = 25.0;
  c.temp_ref_c = 25.0;
  c.temp_tau_s = 2.0;
  c.temp_coeff_dps_per_c = 0.01;
  gyro::SensorModel s(c, 1);
  EXPECT_NEAR(s.temperature_c(), 35.0, 1e-9);
  EXPECT_NEAR(s.bias_dps(2), 1.122 + 0.1, 1e-9);
  s.advance_to(2.0);
  EXPECT_NEAR(s.temperature_c(), 25.0 + 10.0 / std::exp(1.0), 1e-6);
  s.advance_to(40.0);
  EXPECT_NEAR(s.bias_dps(2), 1.122, 1e-6);
  EXPECT_NEAR(s.measured_dps(2), 1.122, 1e-6);
}

TEST(SensorModel, RotationProfileIsMeasured) {
  gyro::SensorConfig c = white_only();
  c.rotation.push_back({1.0, 2.0, {0.0, 0.0, 90.0}});
  gyro::SensorModel s(c, 1);
  // Integrate the measured rate over 3 s at the internal rate: the bias
  // contributes 1.122 * 3 deg, the rotation 90 deg.
  double angle = 0.0;
  for (std::uint64_t t = gyro::SensorModel::kTickNs; t <= 3'000'000'000u; t += gyro::SensorModel::kTickNs) {
    s.advance_to_ns(t);
    angle += s.measured_dps(2) * 125e-6;
    if (t == 1'500'000'000u) {
      EXPECT_EQ(s.true_rate_dps(2), 90.0);
    }
  }
  EXPECT_EQ(s.true_rate_dps(2), 0.0);
  EXPECT_NEAR(angle, 90.0 + 3 * 1.122, 0.02);
}

TEST(SensorModel, BadParametersAreClamped) {
  gyro::SensorConfig c;
  c.noise_density_dps_rthz = -1.0;
  c.bias_tau_s = 0.0;
  c.bias_instability_dps = NAN;
  gyro::SensorModel s(c, 1);
  s.advance_to(0.1);
  EXPECT_TRUE(std::isfinite(s.measured_dps(2)));
  EXPECT_EQ(s.config().noise_density_dps_rthz, 0.0);
  EXPECT_GT(s.config().bias_tau_s, 0.0);
}
