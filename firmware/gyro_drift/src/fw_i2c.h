// fw_i2c.h: the one seam between the firmware's portable core and the I2C
// hardware. The core (fw_mpu6050, fw_device) talks to the sensor only through
// gyro::fw::I2cBus; the sketch implements it with Arduino's Wire library
// (with Wire's timeout, so a stuck bus returns false instead of hanging), and
// the host tests implement it with a fake register file or the shared MPU6050
// model. Register-oriented on purpose: the MPU6050 is a register device, and
// the two operations below are all it needs, plus recover() for a device
// that holds SDA low (fw_i2c_recovery.h).
//
// Freestanding C++11 (the Arduino IDE compiles with -std=gnu++11): no
// standard library beyond <stdint.h>, no Arduino headers.
#ifndef GYRO_FW_I2C_H
#define GYRO_FW_I2C_H

#include <stdint.h>

#include "fw_i2c_recovery.h"

namespace gyro {
namespace fw {

/// A 7-bit-addressed I2C bus with register access. Implementations never
/// block indefinitely: a NACK, an arbitration loss or a timeout is `false`.
class I2cBus {
 public:
  /// Writes `n` bytes (n >= 1) starting at register `reg` of the device at
  /// 7-bit `address` (auto-increment). False when the device did not
  /// acknowledge or the bus timed out.
  virtual bool write_registers(uint8_t address, uint8_t reg, const uint8_t* data, uint8_t n) = 0;
  /// Reads `n` bytes (1..32) starting at register `reg` into `out`
  /// (write reg, repeated start, read). False, with `out` unspecified, when
  /// the device did not acknowledge, returned fewer bytes, or the bus timed
  /// out.
  virtual bool read_registers(uint8_t address, uint8_t reg, uint8_t* out, uint8_t n) = 0;
  /// Frees the bus when a device holds SDA low (recover_i2c_bus() on the
  /// bus's lines, the I2C peripheral switched off meanwhile), and leaves it
  /// ready for the next transfer. Call before (re-)initialising a device.
  virtual I2cRecovery recover() = 0;

 protected:
  // Not deleted through the interface (no heap on the AVR).
  ~I2cBus() {}
};

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_I2C_H
