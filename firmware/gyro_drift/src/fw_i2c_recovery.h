// fw_i2c_recovery.h: frees an I2C bus whose SDA line a device holds low.
//
// A device cut off in the middle of a read (the master was reset, or a
// glitch swallowed a clock) keeps driving its next data bit, maybe a 0, and
// waits for SCL. While it holds SDA low no master can make a START: every
// transfer fails, and re-initialising the sensor cannot help. The cure is
// to clock the device through the rest of its byte -- at most 8 data bits
// and the acknowledge slot, so up to 9 SCL clocks until SDA reads high --
// and then to make a STOP, after which every device is idle again.
//
// The lines are driven by software (the TWI peripheral off) through the
// I2cLines seam: the board implements it on the Nano's A4/A5 pins, the host
// tests with a simulated device.
//
//   gyro::fw::I2cRecovery r = gyro::fw::recover_i2c_bus(lines);
//   if (r.status == gyro::fw::kI2cBusStuck) { /* a hardware fault */ }
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_I2C_RECOVERY_H
#define GYRO_FW_I2C_RECOVERY_H

#include <stdint.h>

namespace gyro {
namespace fw {

/// SDA and SCL as open-drain lines (driven low, or released to the pull-up).
class I2cLines {
 public:
  /// Drives SCL low (`low` true) or releases it.
  virtual void pull_scl_low(bool low) = 0;
  /// Drives SDA low (`low` true) or releases it.
  virtual void pull_sda_low(bool low) = 0;
  /// True when SCL reads high.
  virtual bool scl_high() = 0;
  /// True when SDA reads high.
  virtual bool sda_high() = 0;
  /// Waits half a clock period (5 us: 100 kHz, which every device takes).
  virtual void half_period() = 0;

 protected:
  ~I2cLines() {}
};

/// The outcome of a recovery.
enum I2cRecoveryStatus {
  kI2cBusIdle = 0,   ///< both lines were high: nothing was done
  kI2cBusFreed = 1,  ///< SDA was held low; clocked free, then a STOP
  kI2cBusStuck = 2,  ///< SDA still low after kI2cRecoveryMaxClocks, or SCL held low
};

/// What recover_i2c_bus() did.
struct I2cRecovery {
  uint8_t status;  ///< an I2cRecoveryStatus
  uint8_t clocks;  ///< SCL clocks given (0..kI2cRecoveryMaxClocks)
};

/// At most this many clocks: 8 data bits and the acknowledge slot.
const uint8_t kI2cRecoveryMaxClocks = 9;

/// Releases both lines; when SDA (or SCL) reads low, clocks SCL until SDA
/// reads high (at most kI2cRecoveryMaxClocks times), then makes a STOP (SDA
/// rising while SCL is high). The caller has switched the I2C peripheral
/// off and switches it on again afterwards. Takes at most about 0.2 ms.
I2cRecovery recover_i2c_bus(I2cLines& lines);

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_I2C_RECOVERY_H
