// fw_mpu6050.h: the MPU6050 register access the firmware needs, behind the
// I2cBus seam (fw_i2c.h), so the same code runs on the Nano and in host tests.
//
// What it does, in order (begin):
//   1. read WHO_AM_I (0x75); an MPU6050 answers 0x68. No answer or another
//      value is a sensor fault (reported through the protocol, never a hang);
//   2. PWR_MGMT_1 (0x6B) = 0x03: leave sleep, clock from the Z gyro's PLL
//      (the datasheet's recommended clock; more stable than the internal
//      8 MHz oscillator);
//   3. CONFIG (0x1A) = DLPF_CFG, SMPLRT_DIV (0x19), GYRO_CONFIG (0x1B) =
//      FS_SEL << 3; each written value is read back and compared.
// Then read_gyro_z() reads GYRO_ZOUT_H/L (0x47, 0x48): a big-endian two's
// complement int16 in LSB (131 LSB per deg/s at FS_SEL = 0); read_temperature()
// TEMP_OUT (0x41, 0x42); read_outputs() all 14 output bytes in one burst.
//
// The defaults (kDefaultConfig): DLPF_CFG = 2 (gyro bandwidth 98 Hz, delay
// 2.8 ms, internal rate 1 kHz), SMPLRT_DIV = 0 (output rate 1 kHz), FS_SEL =
// 0 (+-250 deg/s). 98 Hz is just under the 100 Hz Nyquist limit of the
// paper's 5 ms bias samples, so the samples are not aliased and the per-sample
// white noise is the datasheet's 0.005 deg/s/sqrt(Hz) over ~100 Hz (about
// 0.07 deg/s; docs/design.md, "The noise of one sample"); the 1 kHz output
// rate is the fastest the integration loop can use. docs/firmware.md explains
// the choice.
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_MPU6050_H
#define GYRO_FW_MPU6050_H

#include <stdint.h>

#include "fw_i2c.h"
#include "gyro/mpu6050_registers.h"

namespace gyro {
namespace fw {
/// The sensor settings the firmware writes.
struct Mpu6050Config {
  uint8_t dlpf_cfg;    ///< 0..6, CONFIG bits 2..0
  uint8_t smplrt_div;  ///< output rate = (dlpf_cfg ? 1 kHz : 8 kHz) / (1 + smplrt_div)
  uint8_t fs_sel;      ///< 0..3: +-250/500/1000/2000 deg/s
};

/// The firmware's settings: DLPF 98 Hz, 1 kHz output, +-250 deg/s.
const Mpu6050Config kDefaultMpu6050Config = {2, 0, 0};

/// Outcome of Mpu6050::begin().
enum Mpu6050Status {
  kMpu6050Ok = 0,         ///< found and configured
  kMpu6050NoAnswer = 1,   ///< an I2C transfer failed (missing sensor, stuck bus)
  kMpu6050WrongId = 2,    ///< WHO_AM_I answered but is not 0x68
  kMpu6050BadConfig = 3,  ///< a configuration register did not read back
};

/// The MPU6050 on an I2cBus. Holds no other state than the bus, the address
/// and the last WHO_AM_I value.
class Mpu6050 {
 public:
  /// A driver for the device at `address` (7-bit) on `bus`. Does no I/O.
  explicit Mpu6050(I2cBus& bus, uint8_t address = kMpu6050Address);

  /// Checks WHO_AM_I, wakes the sensor and writes `config` (see the file
  /// comment). Returns kMpu6050Ok, or which step failed; never blocks beyond
  /// the bus's own timeout. Safe to call again (re-initialises).
  Mpu6050Status begin(const Mpu6050Config& config);

  /// Reads the Z rate into `raw_lsb` (two's complement, LSB; -32768..32767).
  /// False on an I2C failure, leaving `raw_lsb` alone.
  bool read_gyro_z(int16_t& raw_lsb);

  /// Reads TEMP_OUT (0x41, 0x42) into `raw_lsb` (deg C = raw / 340 + 36.53).
  /// False on an I2C failure, leaving `raw_lsb` alone.
  bool read_temperature(int16_t& raw_lsb);

  /// Reads the 14 output bytes (ACCEL_XOUT_H 0x3B .. GYRO_ZOUT_L 0x48) in one
  /// burst, i.e. one sample of every channel, into `raw[7]` in register
  /// order: accel X, Y, Z, TEMP_OUT, gyro X, Y, Z (LSB). False on an I2C
  /// failure, leaving `raw` alone.
  bool read_outputs(int16_t raw[7]);

  /// WHO_AM_I as read by the last begin(); 0 when it could not be read.
  uint8_t who_am_i() const { return who_am_i_; }

 private:
  bool write_checked(uint8_t reg, uint8_t value);

  I2cBus& bus_;
  uint8_t address_;
  uint8_t who_am_i_;
};

/// Decodes a big-endian two's complement int16 from two register bytes, with
/// shifts and without implementation-defined conversion (0x8000 -> -32768).
inline int16_t int16_from_be(uint8_t hi, uint8_t lo) {
  const uint16_t u = static_cast<uint16_t>(static_cast<uint16_t>(static_cast<uint16_t>(hi) << 8) | lo);
  if (u & 0x8000u) {
    // -(~u) - 1 stays in range for every u >= 0x8000.
    return static_cast<int16_t>(-static_cast<int16_t>(static_cast<uint16_t>(~u)) - 1);
  }
  return static_cast<int16_t>(u);
}

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_MPU6050_H
