// fw_mpu6050.cpp: see fw_mpu6050.h.
#include "fw_mpu6050.h"

namespace gyro {
namespace fw {

Mpu6050::Mpu6050(I2cBus& bus, uint8_t address) : bus_(bus), address_(address), who_am_i_(0) {}

bool Mpu6050::write_checked(uint8_t reg, uint8_t value) {
  if (!bus_.write_registers(address_, reg, &value, 1)) return false;
  uint8_t back = 0;
  if (!bus_.read_registers(address_, reg, &back, 1)) return false;
  return back == value;
}

Mpu6050Status Mpu6050::begin(const Mpu6050Config& config) {
  uint8_t id = 0;
  if (!bus_.read_registers(address_, reg(Register::who_am_i), &id, 1)) {
    who_am_i_ = 0;
    return kMpu6050NoAnswer;
  }
  who_am_i_ = id;
  if (id != kMpu6050WhoAmI) return kMpu6050WrongId;

  const uint8_t pwr = kPwrClockPllZ;
  if (!bus_.write_registers(address_, reg(Register::pwr_mgmt_1), &pwr, 1)) return kMpu6050NoAnswer;
  const uint8_t dlpf = static_cast<uint8_t>(config.dlpf_cfg & 0x07u);
  const uint8_t fs = static_cast<uint8_t>((config.fs_sel & 0x03u) << kFsSelShift);
  if (!write_checked(reg(Register::config), dlpf) ||
      !write_checked(reg(Register::smplrt_div), config.smplrt_div) ||
      !write_checked(reg(Register::gyro_config), fs)) {
    return kMpu6050BadConfig;
  }
  uint8_t back = 0;
  if (!bus_.read_registers(address_, reg(Register::pwr_mgmt_1), &back, 1) || back != pwr) {
    return kMpu6050BadConfig;
  }
  return kMpu6050Ok;
}

bool Mpu6050::read_gyro_z(int16_t& raw_lsb) {
  uint8_t b[2] = {0, 0};
  if (!bus_.read_registers(address_, reg(Register::gyro_zout_h), b, 2)) return false;
  raw_lsb = int16_from_be(b[0], b[1]);
  return true;
}

bool Mpu6050::read_temperature(int16_t& raw_lsb) {
  uint8_t b[2] = {0, 0};
  if (!bus_.read_registers(address_, reg(Register::temp_out_h), b, 2)) return false;
  raw_lsb = int16_from_be(b[0], b[1]);
  return true;
}

bool Mpu6050::read_outputs(int16_t raw[7]) {
  uint8_t b[14];
  if (!bus_.read_registers(address_, reg(Register::accel_xout_h), b, 14)) return false;
  for (uint8_t i = 0; i < 7; ++i) raw[i] = int16_from_be(b[2 * i], b[2 * i + 1]);
  return true;
}

}  // namespace fw
}  // namespace gyro
