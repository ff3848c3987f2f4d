// Tests of the firmware core against the shared MPU6050 model
// (gyro/mpu6050.h + gyro/sensor_model.h: the same model the virtual rig and
// the report's Monte Carlo use): the bias estimate is within statistical
// error of the model's bias, the spread is the model's noise, the yaw follows
// the model's truth; and the measured answer to the paper's future-work
// remark: binary32 (the AVR's float) paper-style integration against the
// integer one on the same hour of data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

#include "fake_bus.h"
#include "fw_device.h"
#include "fw_integrator.h"
#include "fw_mpu6050.h"
#include "gyro/mpu6050.h"
#include "gyro/sensor_model.h"
#include "gyro/wire.h"

namespace gyro::fw {
namespace {

namespace w = gyro::wire;
using test::CaptureOut;
using test::ModelBus;

constexpr double kLsbPerDps = 131.0;

// The device on the model; device time = simulated time (no wrap in these
// runs, which start at 0).
struct Rig {
  explicit Rig(gyro::SensorConfig config = {}, std::uint64_t seed = 11) : model(config, seed), bus(model) {}
  void at(std::uint64_t t_us) {
    t = t_us;
    bus.set_time_us(t);
  }
  void begin() {
    at(t);
    dev.begin(static_cast<std::uint32_t>(t));
  }
  void run_for(std::uint64_t us, std::uint64_t step_us = 1000) {
    const std::uint64_t end = t + us;
    while (t < end) {
      at(t + step_us);
      dev.poll(static_cast<std::uint32_t>(t));
    }
  }
  void send(const std::uint8_t* bytes, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) dev.on_byte(bytes[i], static_cast<std::uint32_t>(t));
  }
  gyro::Mpu6050 model;
  ModelBus bus;
  CaptureOut out;
  Device dev{bus, out};
  std::uint64_t t = 0;
};

TEST(FwModel, DeviceBootsOnTheModel) {
  Rig rig;
  rig.begin();
  EXPECT_FALSE(rig.model.asleep()) << "woken";
  EXPECT_EQ(rig.model.peek(gyro::Register::config), 2);
  EXPECT_EQ(rig.model.sample_period_ns(), 1000000u) << "1 kHz output";
  rig.run_for(200000);
  EXPECT_EQ(rig.dev.flags(), 0);
  EXPECT_EQ(rig.bus.z_reads.size() - rig.dev.integrator().steps(), 10u) << "10 bias samples";
}

TEST(FwModel, BiasIsWithinStatisticalErrorOfTheModelsBias) {
  Rig rig;
  rig.begin();
  rig.run_for(300000);
  rig.bus.z_reads.clear();
  const std::uint16_t n = 1000;
  std::uint8_t cmd[w::kCalibrateCommandSize];
  w::encode_calibrate_command(n, 5000, cmd);
  rig.send(cmd, sizeof cmd);
  rig.run_for(5000ull * n + 1000);
  const auto frames = rig.out.frames();
  ASSERT_EQ(frames.size(), 2u);
  w::CalibrationFrame cal{};
  ASSERT_TRUE(w::decode(frames[1].data(), cal));
  ASSERT_EQ(cal.status, w::kStatusOk);
  ASSERT_EQ(rig.bus.z_reads.size(), n + 1u) << "N samples, then one integration step";

  // Truth: the model's bias at each sampled instant, and its noise.
  double true_bias_lsb = 0;
  double noise_ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = rig.bus.z_reads[i];
    true_bias_lsb += s.bias_dps[2] * s.lsb_per_dps;
  }
  true_bias_lsb /= n;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = rig.bus.z_reads[i];
    const double e = s.gyro_raw[2] - s.bias_dps[2] * s.lsb_per_dps;
    noise_ss += e * e;
  }
  const double noise_sd_lsb = std::sqrt(noise_ss / n);
  const double estimate_lsb = static_cast<double>(cal.bias_sum) / n;
  const double standard_error = noise_sd_lsb / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(estimate_lsb, true_bias_lsb, 5 * standard_error)
      << "model bias " << true_bias_lsb / kLsbPerDps << " deg/s";
  EXPECT_NEAR(estimate_lsb / kLsbPerDps, 1.122, 0.05) << "the model's default Z offset";
  // The spread is the model's white noise at DLPF_CFG 2 (what the samples
  // scatter by around the model's true bias, quantisation included).
  EXPECT_NEAR(cal.spread_mlsb / 1000.0, noise_sd_lsb, 0.1 * noise_sd_lsb);
  EXPECT_GT(noise_sd_lsb, 3.0) << "the model is noisy: the check above can fail";
}

// The device's yaw against the model's truth: the integral of
// (true rate + true bias - estimated bias) over the same reads.
double truth_yaw_deg(const std::vector<gyro::Mpu6050Sample>& reads, std::size_t first,
                     std::uint64_t t0_us, double bias_est_lsb) {
  double yaw = 0;
  std::uint64_t prev = t0_us;
  for (std::size_t i = first; i < reads.size(); ++i) {
    // The read's time is the latch time rounded to the poll (1 ms grid,
    // latches on the same grid).
    const std::uint64_t t_us = reads[i].t_ns / 1000u;
    const double rate = reads[i].true_rate_dps[2] + reads[i].bias_dps[2] - bias_est_lsb / kLsbPerDps;
    yaw += rate * static_cast<double>(t_us - prev) * 1e-6;
    prev = t_us;
  }
  return yaw;
}

void expect_yaw_follows_truth(const gyro::SensorConfig& config, std::uint64_t run_us,
                              double expected_rotation_deg) {
  Rig rig(config);
  rig.begin();
  rig.run_for(Device::kStartupSettleUs + 45000);  // the 10th sample on the last poll
  ASSERT_FALSE(rig.dev.calibrating());
  const std::size_t first = rig.bus.z_reads.size();
  const std::uint64_t t0 = rig.t;
  rig.run_for(run_us);
  const double bias_est = static_cast<double>(rig.dev.integrator().bias_sum()) / rig.dev.integrator().samples();
  const double truth = truth_yaw_deg(rig.bus.z_reads, first, t0, bias_est);
  const double got = rig.dev.integrator().yaw_udeg() * 1e-6;
  // What separates them is white noise integrated over the run
  // (0.005 deg/s/sqrt(Hz) * sqrt(t)) plus quantisation: 5 sigma.
  const double sigma = 0.005 * std::sqrt(static_cast<double>(run_us) * 1e-6);
  EXPECT_NEAR(got, truth, 5 * sigma + 0.01);
  EXPECT_NEAR(truth, expected_rotation_deg, 2.0) << "the truth is what was commanded, plus drift";
  std::cout << "[ yaw ] after " << static_cast<double>(run_us) * 1e-6 << " s: device " << got << " deg, truth " << truth
            << " deg, commanded " << expected_rotation_deg << " deg\n";
}

TEST(FwModel, StillSensorYawDriftMatchesTheModel) { expect_yaw_follows_truth({}, 60000000, 0.0); }

TEST(FwModel, RotationIsIntegrated) {
  gyro::SensorConfig config;
  config.rotation.push_back({2.0, 8.0, {0.0, 0.0, 15.0}});  // 90 deg about Z
  expect_yaw_follows_truth(config, 10000000, 90.0);
}

TEST(FwModel, MissingSensorOnTheModel) {
  Rig rig;
  rig.model.set_responding(false);
  rig.begin();
  rig.run_for(200000);
  EXPECT_EQ(rig.dev.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
  rig.dev.on_byte(w::kRequestPaper, static_cast<std::uint32_t>(rig.t));
  const auto frames = rig.out.frames();
  ASSERT_EQ(frames.size(), 1u);
  w::PaperFrame p{};
  ASSERT_TRUE(w::decode(frames[0].data(), p));
  EXPECT_EQ(p.yaw_binary16, w::kBinary16QuietNaN);
}

// The paper's arithmetic on the AVR: float (binary32) bias, rate and dt,
// Yaw += Z_calib * dt in float.
struct PaperFloatIntegrator {
  float bias_lsb = 0;
  float yaw_deg = 0;
  void step(std::int16_t raw, std::uint32_t dt_us) {
    const float z_calib_dps = (static_cast<float>(raw) - bias_lsb) / 131.0f;
    const float dt_s = static_cast<float>(dt_us) / 1000000.0f;
    yaw_deg = yaw_deg + z_calib_dps * dt_s;
  }
};

TEST(FwModelSlow, FloatVersusIntegerIntegrationOverAnHour) {
  // One hour of the model's Z output, read every ~1 ms with loop jitter
  // (0.98..1.02 ms), bias from the paper's N = 10 samples 5 ms apart.
  gyro::Mpu6050 model(gyro::SensorConfig{}, 2023);
  ModelBus bus(model);
  Mpu6050 drv(bus);
  ASSERT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050Ok);
  std::uint64_t t_us = 100000;
  std::int32_t bias_sum = 0;
  const std::uint16_t n = 10;
  for (int i = 0; i < n; ++i) {
    t_us += 5000;
    model.advance_to_ns(t_us * 1000);
    bias_sum += model.latest().gyro_raw[2];
  }
  Integrator fixed;
  fixed.reset(bias_sum, n, static_cast<std::uint32_t>(t_us), 0);
  PaperFloatIntegrator paper;
  paper.bias_lsb = static_cast<float>(bias_sum) / static_cast<float>(n);
  long double ref = 0;
  const long double bias_ld = static_cast<long double>(bias_sum) / n;
  gyro::Rng jitter(99);
  const std::uint64_t end_us = t_us + 3600ull * 1000000ull;
  long double max_float_err = 0;
  while (t_us < end_us) {
    const auto dt = static_cast<std::uint32_t>(980 + jitter.next_u64() % 41);
    t_us += dt;
    model.advance_to_ns(t_us * 1000);
    const std::int16_t raw = model.latest().gyro_raw[2];
    fixed.step(raw, static_cast<std::uint32_t>(t_us));
    paper.step(raw, dt);
    ref += (static_cast<long double>(raw) - bias_ld) / 131.0L * dt / 1e6L;
    max_float_err = std::fmax(max_float_err, std::fabs(static_cast<long double>(paper.yaw_deg) - ref));
  }
  const long double int_err = std::fabs(fixed.yaw_udeg() * 1e-6L - ref);
  const long double float_err = std::fabs(static_cast<long double>(paper.yaw_deg) - ref);
  std::cout << "[ float vs integer, 1 h at 1 kHz, N = 10 ] reference yaw " << static_cast<double>(ref)
            << " deg; integer error " << static_cast<double>(int_err) << " deg; binary32 error "
            << static_cast<double>(float_err) << " deg (largest during the hour "
            << static_cast<double>(max_float_err) << " deg)\n";
  ::testing::Test::RecordProperty("reference_yaw_deg", std::to_string(static_cast<double>(ref)));
  ::testing::Test::RecordProperty("integer_error_deg", std::to_string(static_cast<double>(int_err)));
  ::testing::Test::RecordProperty("float_error_deg", std::to_string(static_cast<double>(float_err)));
  EXPECT_LT(int_err, 1e-6L);
  EXPECT_FALSE(fixed.saturated());
  EXPECT_GT(float_err, int_err) << "binary32 accumulates rounding";
}

}  // namespace
}  // namespace gyro::fw
