// Tests of fw_mpu6050.h: the register access of the firmware's MPU6050
// driver on a bare register file and on the shared model.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "fake_bus.h"
#include "fw_mpu6050.h"
#include "gyro/mpu6050.h"

namespace gyro::fw {
namespace {

using test::ModelBus;
using test::RegisterBus;

TEST(FwMpu6050, Int16DecodeCoversTheWholeRange) {
  EXPECT_EQ(int16_from_be(0x00, 0x00), 0);
  EXPECT_EQ(int16_from_be(0x00, 0x01), 1);
  EXPECT_EQ(int16_from_be(0x7F, 0xFF), 32767);
  EXPECT_EQ(int16_from_be(0x80, 0x00), -32768);
  EXPECT_EQ(int16_from_be(0xFF, 0xFF), -1);
  EXPECT_EQ(int16_from_be(0xFF, 0x6D), -147);
  EXPECT_EQ(int16_from_be(0x01, 0x00), 256);
}

TEST(FwMpu6050, BeginChecksIdThenWakesAndConfigures) {
  RegisterBus bus;
  Mpu6050 drv(bus);
  const Mpu6050Config cfg = {3, 4, 1};
  ASSERT_EQ(drv.begin(cfg), kMpu6050Ok);
  EXPECT_EQ(drv.who_am_i(), 0x68);
  const std::vector<std::pair<std::uint8_t, std::uint8_t>> expected = {
      {0x6B, 0x03}, {0x1A, 3}, {0x19, 4}, {0x1B, 1 << 3}};
  EXPECT_EQ(bus.writes, expected) << "PWR_MGMT_1, CONFIG, SMPLRT_DIV, GYRO_CONFIG in that order";
}

TEST(FwMpu6050, NoAnswerIsReportedAndIdIsZero) {
  RegisterBus bus;
  bus.responding = false;
  Mpu6050 drv(bus);
  EXPECT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050NoAnswer);
  EXPECT_EQ(drv.who_am_i(), 0);
  std::int16_t raw = 123;
  EXPECT_FALSE(drv.read_gyro_z(raw));
  EXPECT_EQ(raw, 123) << "left alone on failure";
}

TEST(FwMpu6050, WrongAddressIsNoAnswer) {
  RegisterBus bus(0x69);  // AD0 high, but the firmware expects AD0 low
  Mpu6050 drv(bus);
  EXPECT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050NoAnswer);
}

TEST(FwMpu6050, WrongIdIsNotConfigured) {
  RegisterBus bus(0x68, 0x98);
  Mpu6050 drv(bus);
  EXPECT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050WrongId);
  EXPECT_EQ(drv.who_am_i(), 0x98);
  EXPECT_TRUE(bus.writes.empty());
}

TEST(FwMpu6050, ReadGyroZDecodesBigEndian) {
  RegisterBus bus;
  Mpu6050 drv(bus);
  bus.z_queue = {-32768, -147, 32767};
  std::int16_t raw = 0;
  ASSERT_TRUE(drv.read_gyro_z(raw));
  EXPECT_EQ(raw, -32768);
  ASSERT_TRUE(drv.read_gyro_z(raw));
  EXPECT_EQ(raw, -147);
  ASSERT_TRUE(drv.read_gyro_z(raw));
  EXPECT_EQ(raw, 32767);
}

TEST(FwMpu6050, ConfiguresTheSharedModel) {
  gyro::Mpu6050 model;
  ModelBus bus(model);
  Mpu6050 drv(bus);
  ASSERT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050Ok);
  EXPECT_FALSE(model.asleep());
  EXPECT_EQ(model.peek(gyro::Register::pwr_mgmt_1), 0x03);
  EXPECT_EQ(model.peek(gyro::Register::config), 2);
  EXPECT_EQ(model.peek(gyro::Register::gyro_config), 0);
  EXPECT_EQ(model.sample_period_ns(), 1000000u);
  bus.set_time_us(50000);
  std::int16_t raw = 0;
  ASSERT_TRUE(drv.read_gyro_z(raw));
  EXPECT_EQ(raw, model.snapshot().gyro_raw[2]);
  EXPECT_NEAR(raw / 131.0, 1.122, 0.5) << "the model's Z offset plus noise";
}

// The 14-byte burst is one sample of the shared model: every channel of the
// same snapshot, in register order; TEMP_OUT alone reads the same die.
TEST(FwMpu6050, BurstReadsOneSampleOfEveryChannel) {
  gyro::SensorConfig c;
  c.temp_start_c = 45.0;  // a warm die, so TEMP_OUT is not the default
  gyro::Mpu6050 model(c, 5);
  ModelBus bus(model);
  Mpu6050 drv(bus);
  ASSERT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050Ok);
  for (std::uint64_t t_us = 50000; t_us < 60000; t_us += 1000) {
    bus.set_time_us(t_us);
    std::int16_t raw[7] = {};
    ASSERT_TRUE(drv.read_outputs(raw));
    const gyro::Mpu6050Sample& s = model.snapshot();
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(raw[i], s.accel_raw[static_cast<std::size_t>(i)]) << "accel " << i;
      EXPECT_EQ(raw[4 + i], s.gyro_raw[static_cast<std::size_t>(i)]) << "gyro " << i;
    }
    EXPECT_EQ(raw[3], s.temp_raw);
    EXPECT_NEAR(raw[2] / 16384.0, 1.0, 0.05) << "gravity on +Z";
    EXPECT_NEAR(raw[3] / 340.0 + 36.53, 45.0, 0.1) << "the die's temperature";
    std::int16_t temp = 0;
    ASSERT_TRUE(drv.read_temperature(temp));
    EXPECT_EQ(temp, s.temp_raw);
  }
  model.set_responding(false);
  std::int16_t raw[7] = {1, 2, 3, 4, 5, 6, 7};
  EXPECT_FALSE(drv.read_outputs(raw));
  EXPECT_EQ(raw[0], 1) << "left alone on a failure";
  std::int16_t temp = 9;
  EXPECT_FALSE(drv.read_temperature(temp));
  EXPECT_EQ(temp, 9);
}

TEST(FwMpu6050, ModelThatStopsAnsweringFailsTheRead) {
  gyro::Mpu6050 model;
  ModelBus bus(model);
  Mpu6050 drv(bus);
  ASSERT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050Ok);
  model.set_responding(false);
  std::int16_t raw = 0;
  EXPECT_FALSE(drv.read_gyro_z(raw));
  EXPECT_EQ(drv.begin(kDefaultMpu6050Config), kMpu6050NoAnswer);
}

}  // namespace
}  // namespace gyro::fw
