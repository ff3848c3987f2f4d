// gyro/mpu6050_registers.h: the MPU6050 register map (MPU-6000/6050 register
// map rev. 4.2), once for both sides: the firmware's driver writes these
// registers, libgyro's simulated sensor (gyro/mpu6050.h) gives them meaning.
// Freestanding C++11 (<stdint.h> only), so the Arduino sketch (avr-gcc)
// includes this very file, as it does gyro/wire.h.
//
//   uint8_t fs = static_cast<uint8_t>(fs_sel << gyro::kFsSelShift);
//   bus.write_registers(gyro::kMpu6050Address, gyro::reg(gyro::Register::gyro_config), &fs, 1);
#ifndef GYRO_MPU6050_REGISTERS_H
#define GYRO_MPU6050_REGISTERS_H

#include <stdint.h>

namespace gyro {

/// The registers the firmware or the model touch.
enum class Register : uint8_t {
  smplrt_div = 0x19,    ///< sample rate = gyro output rate / (1 + SMPLRT_DIV)
  config = 0x1A,        ///< bits 2:0 DLPF_CFG
  gyro_config = 0x1B,   ///< bits 4:3 FS_SEL
  accel_config = 0x1C,  ///< bits 4:3 AFS_SEL
  fifo_en = 0x23,
  int_pin_cfg = 0x37,
  int_enable = 0x38,
  int_status = 0x3A,    ///< bit 0 DATA_RDY
  accel_xout_h = 0x3B,  ///< first of the 14 output bytes
  accel_xout_l = 0x3C,
  accel_yout_h = 0x3D,
  accel_yout_l = 0x3E,
  accel_zout_h = 0x3F,
  accel_zout_l = 0x40,
  temp_out_h = 0x41,
  temp_out_l = 0x42,
  gyro_xout_h = 0x43,
  gyro_xout_l = 0x44,
  gyro_yout_h = 0x45,
  gyro_yout_l = 0x46,
  gyro_zout_h = 0x47,  ///< GYRO_ZOUT[15:8]; GYRO_ZOUT_L follows
  gyro_zout_l = 0x48,  ///< last of the 14 output bytes
  signal_path_reset = 0x68,
  user_ctrl = 0x6A,
  pwr_mgmt_1 = 0x6B,  ///< bit 7 DEVICE_RESET, bit 6 SLEEP, bits 2:0 CLKSEL
  pwr_mgmt_2 = 0x6C,
  who_am_i = 0x75,  ///< bits 6:1 of the address: reads 0x68
};

/// The register number of `r`.
constexpr uint8_t reg(Register r) { return static_cast<uint8_t>(r); }

/// The 7-bit I2C address with AD0 tied low (0x69 with AD0 high).
const uint8_t kMpu6050Address = 0x68;
/// What WHO_AM_I reads on a genuine MPU6050.
const uint8_t kMpu6050WhoAmI = 0x68;
/// PWR_MGMT_1 bits and the value the firmware writes: awake, clock from the
/// Z gyro's PLL (the datasheet's recommended clock).
const uint8_t kPwrDeviceReset = 0x80;
const uint8_t kPwrSleep = 0x40;
const uint8_t kPwrClockPllZ = 0x03;
/// FS_SEL and AFS_SEL occupy bits 4:3 of GYRO_CONFIG and ACCEL_CONFIG.
const uint8_t kFsSelShift = 3;

}  // namespace gyro

#endif  // GYRO_MPU6050_REGISTERS_H
