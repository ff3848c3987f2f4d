// Tests of gyro/mpu6050.h: the register file through I2C transactions
// (WHO_AM_I, sleep and reset, auto-increment, burst consistency, NACK, fault
// injection, sample rate, full scale, byte order) and a Monte Carlo of the
// paper's protocol run through the registers, landing near the paper's
// magnitudes.
#include "gyro/mpu6050.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using gyro::Mpu6050;
using gyro::Register;
using gyro::reg;

// A tiny bus master, the way the Arduino Wire library drives the part.
bool write_regs(Mpu6050& m, std::uint8_t first, const std::vector<std::uint8_t>& bytes) {
  if (!m.start(0x68, false)) return false;
  bool ok = m.write_byte(first);
  for (std::uint8_t b : bytes) ok = m.write_byte(b) && ok;
  m.stop();
  return ok;
}

std::vector<std::uint8_t> read_regs(Mpu6050& m, std::uint8_t first, std::size_t n) {
  std::vector<std::uint8_t> out;
  if (!m.start(0x68, false) || !m.write_byte(first)) return out;
  if (!m.start(0x68, true)) return out;  // repeated start
  for (std::size_t i = 0; i < n; ++i) out.push_back(m.read_byte(i + 1 < n));
  m.stop();
  return out;
}

std::int16_t be16(std::uint8_t hi, std::uint8_t lo) {
  const auto u = static_cast<std::uint16_t>((hi << 8) | lo);
  return static_cast<std::int16_t>(u >= 0x8000u ? static_cast<int>(u) - 65536 : static_cast<int>(u));
}

std::int16_t read_gyro_z(Mpu6050& m) {
  const auto b = read_regs(m, reg(Register::gyro_zout_h), 2);
  return b.size() == 2 ? be16(b[0], b[1]) : std::int16_t{0};
}

void wake(Mpu6050& m) { ASSERT_TRUE(write_regs(m, reg(Register::pwr_mgmt_1), {0x00})); }

}  // namespace

TEST(Mpu6050, WhoAmIAndPowerOnState) {
  Mpu6050 m;
  const auto who = read_regs(m, reg(Register::who_am_i), 1);
  ASSERT_EQ(who.size(), 1u);
  EXPECT_EQ(who[0], 0x68);
  EXPECT_EQ(m.peek(Register::pwr_mgmt_1), 0x40);
  EXPECT_TRUE(m.asleep());
}

TEST(Mpu6050, AsleepOutputsStayZeroAwakeTheyFollowTheSensor) {
  Mpu6050 m;
  m.advance_to(0.05);
  EXPECT_EQ(read_gyro_z(m), 0);
  wake(m);
  EXPECT_FALSE(m.asleep());
  double sum = 0.0;
  for (int i = 1; i <= 200; ++i) {
    m.advance_to(0.05 + 0.005 * i);
    sum += read_gyro_z(m);
  }
  // Mean of 200 samples: 1.122 deg/s * 131 = 147 LSB, sd 10.5 / sqrt(200).
  EXPECT_NEAR(sum / 200.0, 1.122 * 131.0, 5.0);
}

TEST(Mpu6050, OtherAddressesAreNacked) {
  Mpu6050 m;
  EXPECT_FALSE(m.start(0x69, false));
  EXPECT_FALSE(m.write_byte(0x6B));
  EXPECT_FALSE(m.start(0x50, true));
  EXPECT_EQ(m.read_byte(false), 0xFF);
  m.stop();
  Mpu6050 high({}, 1, /*ad0_high=*/true);
  EXPECT_FALSE(high.start(0x68, false));
  EXPECT_TRUE(high.start(0x69, false));
}

TEST(Mpu6050, WritesAutoIncrement) {
  Mpu6050 m;
  ASSERT_TRUE(write_regs(m, reg(Register::smplrt_div), {7, 3, 0x18, 0x08}));
  EXPECT_EQ(m.peek(Register::smplrt_div), 7);
  EXPECT_EQ(m.peek(Register::config), 3);
  EXPECT_EQ(m.peek(Register::gyro_config), 0x18);
  EXPECT_EQ(m.peek(Register::accel_config), 0x08);
  EXPECT_EQ(m.physics().dlpf(), 3);
}

TEST(Mpu6050, ReadOnlyRegistersIgnoreWrites) {
  Mpu6050 m;
  ASSERT_TRUE(write_regs(m, reg(Register::who_am_i), {0x12}));
  EXPECT_EQ(m.peek(Register::who_am_i), 0x68);
  ASSERT_TRUE(write_regs(m, reg(Register::gyro_zout_h), {0x12, 0x34}));
  EXPECT_EQ(m.peek(Register::gyro_zout_h), 0x00);
}

TEST(Mpu6050, BurstReadAutoIncrementsOverAllOutputs) {
  Mpu6050 m;
  wake(m);
  m.advance_to(0.1);
  const auto b = read_regs(m, reg(Register::accel_xout_h), 14);
  ASSERT_EQ(b.size(), 14u);
  const gyro::Mpu6050Sample& s = m.snapshot();
  EXPECT_EQ(be16(b[0], b[1]), s.accel_raw[0]);
  EXPECT_EQ(be16(b[4], b[5]), s.accel_raw[2]);
  EXPECT_NEAR(be16(b[4], b[5]), 16384, 800);  // 1 g on Z, noise sd 148 LSB
  EXPECT_EQ(be16(b[6], b[7]), s.temp_raw);
  EXPECT_EQ(be16(b[6], b[7]), std::lround((25.3 - 36.53) * 340.0));  // big-endian, negative
  EXPECT_EQ(be16(b[8], b[9]), s.gyro_raw[0]);
  EXPECT_EQ(be16(b[12], b[13]), s.gyro_raw[2]);
  EXPECT_NEAR(be16(b[8], b[9]), 4.535 * 131.0, 60);
}

TEST(Mpu6050, BurstIsConsistentWhileSamplesMoveOn) {
  Mpu6050 m;
  wake(m);
  m.advance_to(0.1);
  ASSERT_TRUE(m.start(0x68, false));
  ASSERT_TRUE(m.write_byte(reg(Register::gyro_xout_h)));
  ASSERT_TRUE(m.start(0x68, true));
  const gyro::Mpu6050Sample at_start = m.snapshot();
  std::vector<std::uint8_t> b;
  b.push_back(m.read_byte(true));
  b.push_back(m.read_byte(true));
  m.advance_to(0.2);  // 800 new samples at 8 kHz during the read
  ASSERT_GT(m.latest().index, at_start.index + 700);
  for (int i = 0; i < 4; ++i) b.push_back(m.read_byte(i < 3));
  m.stop();
  EXPECT_EQ(be16(b[0], b[1]), at_start.gyro_raw[0]);
  EXPECT_EQ(be16(b[2], b[3]), at_start.gyro_raw[1]);
  EXPECT_EQ(be16(b[4], b[5]), at_start.gyro_raw[2]);
  // The live registers did move on (a fresh read sees the new sample).
  EXPECT_EQ(read_gyro_z(m), m.latest().gyro_raw[2]);
}

TEST(Mpu6050, DeviceResetRestoresPowerOnValues) {
  Mpu6050 m;
  ASSERT_TRUE(write_regs(m, reg(Register::smplrt_div), {9, 2, 0x18}));
  wake(m);
  m.advance_to(0.05);
  ASSERT_NE(m.peek(Register::gyro_zout_l) | m.peek(Register::gyro_zout_h), 0);
  ASSERT_TRUE(write_regs(m, reg(Register::pwr_mgmt_1), {0x80}));
  EXPECT_EQ(m.peek(Register::pwr_mgmt_1), 0x40);
  EXPECT_EQ(m.peek(Register::smplrt_div), 0);
  EXPECT_EQ(m.peek(Register::config), 0);
  EXPECT_EQ(m.peek(Register::gyro_config), 0);
  EXPECT_EQ(m.peek(Register::gyro_zout_h), 0);
  EXPECT_EQ(m.peek(Register::who_am_i), 0x68);
  EXPECT_EQ(m.physics().dlpf(), 0);
  EXPECT_TRUE(m.asleep());
}

TEST(Mpu6050, StoppedSensorNacksUntilItAnswersAgain) {
  Mpu6050 m;
  m.set_responding(false);
  EXPECT_FALSE(m.start(0x68, false));
  EXPECT_FALSE(m.write_byte(0x75));
  EXPECT_TRUE(read_regs(m, reg(Register::who_am_i), 1).empty());
  EXPECT_EQ(m.counters().transactions_nacked, 2u);
  m.set_responding(true);
  const auto who = read_regs(m, reg(Register::who_am_i), 1);
  ASSERT_EQ(who.size(), 1u);
  EXPECT_EQ(who[0], 0x68);
}

TEST(Mpu6050, SensorStoppingMidTransactionReadsIdleBus) {
  Mpu6050 m;
  ASSERT_TRUE(m.start(0x68, false));
  ASSERT_TRUE(m.write_byte(reg(Register::who_am_i)));
  ASSERT_TRUE(m.start(0x68, true));
  m.set_responding(false);
  EXPECT_EQ(m.read_byte(false), 0xFF);
}

TEST(Mpu6050, SampleRateFollowsDlpfAndDivider) {
  Mpu6050 m;
  wake(m);
  EXPECT_EQ(m.sample_period_ns(), 125'000u);  // DLPF 0: 8 kHz
  ASSERT_TRUE(write_regs(m, reg(Register::smplrt_div), {9, 1}));  // 1 kHz / 10
  EXPECT_EQ(m.sample_period_ns(), 10'000'000u);
  const std::uint64_t before = m.latest().index;
  m.advance_to(1.0);
  EXPECT_NEAR(static_cast<double>(m.latest().index - before), 100.0, 1.0);
}

TEST(Mpu6050, FullScaleChangesTheSensitivity) {
  auto mean_z = [](std::uint8_t fs_sel) {
    Mpu6050 m({}, 3);
    EXPECT_TRUE(write_regs(m, reg(Register::gyro_config), {static_cast<std::uint8_t>(fs_sel << 3)}));
    wake(m);
    double sum = 0.0;
    for (int i = 1; i <= 400; ++i) {
      m.advance_to(0.005 * i);
      sum += read_gyro_z(m);
    }
    return sum / 400.0;
  };
  EXPECT_NEAR(mean_z(0), 1.122 * 131.0, 4.0);
  EXPECT_NEAR(mean_z(3), 1.122 * 16.4, 1.0);
}

TEST(Mpu6050, QuantisationRoundsAndSaturates) {
  EXPECT_EQ(gyro::quantise_int16(1.4), 1);
  EXPECT_EQ(gyro::quantise_int16(-1.6), -2);
  EXPECT_EQ(gyro::quantise_int16(40000.0), 32767);
  EXPECT_EQ(gyro::quantise_int16(-40000.0), -32768);
  gyro::SensorConfig c;
  c.rotation.push_back({0.0, 10.0, {0.0, 0.0, -400.0}});  // beyond +-250 deg/s
  Mpu6050 m(c, 1);
  wake(m);
  m.advance_to(0.5);
  EXPECT_EQ(read_gyro_z(m), -32768);
  EXPECT_EQ(m.latest().true_rate_dps[2], -400.0);
}

TEST(Mpu6050, SameSeedSameReadings) {
  Mpu6050 a({}, 77), b({}, 77);
  wake(a);
  wake(b);
  for (int i = 1; i <= 100; ++i) {
    a.advance_to(0.01 * i);
    b.advance_to(0.01 * i);
    ASSERT_EQ(read_gyro_z(a), read_gyro_z(b));
  }
}

// --- Monte Carlo of the paper's protocol -----------------------------------------
// Per run: configure the sensor as the firmware does (PLL clock, DLPF_CFG = 2,
// SMPLRT_DIV = 0, FS_SEL = 0), wait 0.2 s, bias = mean of N raw Z samples 5 ms
// apart, then integrate (raw - bias) / 131 every 5 ms and record |yaw| every
// 15 ms for 4000 readings; slope of the least-squares line of |yaw| on t.

namespace {

double protocol_slope(int n_samples, std::uint64_t seed) {
  Mpu6050 m({}, seed);
  EXPECT_TRUE(write_regs(m, reg(Register::smplrt_div), {0, 2, 0}));
  EXPECT_TRUE(write_regs(m, reg(Register::pwr_mgmt_1), {0x03}));
  double t = 0.2;
  long long sum = 0;
  for (int i = 0; i < n_samples; ++i) {
    m.advance_to(t);
    sum += read_gyro_z(m);
    t += 0.005;
  }
  const double bias = static_cast<double>(sum) / n_samples;
  double yaw = 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int readings = 4000;
  for (int k = 1; k <= readings * 3; ++k) {
    m.advance_to(t + 0.005 * k);
    yaw += (read_gyro_z(m) - bias) / 131.0 * 0.005;
    if (k % 3 == 0) {
      const double x = 0.005 * k, y = std::fabs(yaw);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
  }
  const double n = readings;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double mean_slope(int n_samples, int runs) {
  double s = 0.0;
  for (int r = 0; r < runs; ++r) s += protocol_slope(n_samples, 1000u + static_cast<std::uint64_t>(r));
  return s / runs;
}

}  // namespace

TEST(Mpu6050Slow, PaperProtocolLandsNearThePaperMagnitudes) {
  // Paper: average slope 0.0198 deg/s at N = 10, 0.0033 at N = 1000 (5 runs
  // each, standard errors 0.014 and 0.001). The model gives 0.0199 and
  // 0.0036 over 200 runs (sd of one run's slope 0.016 and 0.0026); here 40
  // runs each (standard errors 0.0023 and 0.00044), bounds >= 3 of them wide.
  const double n10 = mean_slope(10, 40);
  const double n1000 = mean_slope(1000, 40);
  std::printf("mean slope: N=10 %.4f deg/s, N=1000 %.4f deg/s (paper 0.0198, 0.0033)\n", n10, n1000);
  EXPECT_GT(n10, 0.012);
  EXPECT_LT(n10, 0.028);
  EXPECT_GT(n1000, 0.0020);
  EXPECT_LT(n1000, 0.0050);
  EXPECT_GT(n10 / n1000, 3.0);
}

TEST(Mpu6050, DataReadyIsSetBySamplesAndClearedByReading) {
  Mpu6050 m;
  ASSERT_EQ(read_regs(m, reg(Register::int_status), 1), std::vector<std::uint8_t>{0x00});  // asleep: no sample
  wake(m);
  m.advance_to(0.01);
  EXPECT_EQ(read_regs(m, reg(Register::int_status), 1), std::vector<std::uint8_t>{0x01});
  EXPECT_EQ(read_regs(m, reg(Register::int_status), 1), std::vector<std::uint8_t>{0x00});  // cleared, no new sample
  m.advance_to(0.011);
  EXPECT_EQ(read_regs(m, reg(Register::int_status), 1), std::vector<std::uint8_t>{0x01});
}
