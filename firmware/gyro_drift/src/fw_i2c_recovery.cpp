// fw_i2c_recovery.cpp: see fw_i2c_recovery.h.
#include "fw_i2c_recovery.h"

namespace gyro {
namespace fw {

namespace {
I2cRecovery result(I2cRecoveryStatus status, uint8_t clocks) {
  I2cRecovery r;
  r.status = static_cast<uint8_t>(status);
  r.clocks = clocks;
  return r;
}
}  // namespace

I2cRecovery recover_i2c_bus(I2cLines& lines) {
  lines.pull_sda_low(false);
  lines.pull_scl_low(false);
  lines.half_period();
  // A device stretching SCL for ever is beyond a master's help.
  if (!lines.scl_high()) return result(kI2cBusStuck, 0);
  if (lines.sda_high()) return result(kI2cBusIdle, 0);

  uint8_t clocks = 0;
  while (!lines.sda_high() && clocks < kI2cRecoveryMaxClocks) {
    lines.pull_scl_low(true);
    lines.half_period();
    lines.pull_scl_low(false);
    lines.half_period();
    ++clocks;
    if (!lines.scl_high()) return result(kI2cBusStuck, clocks);
  }
  if (!lines.sda_high()) return result(kI2cBusStuck, clocks);

  // STOP: SDA may only change while SCL is low, and rises while SCL is high.
  lines.pull_scl_low(true);
  lines.half_period();
  lines.pull_sda_low(true);
  lines.half_period();
  lines.pull_scl_low(false);
  lines.half_period();
  lines.pull_sda_low(false);
  lines.half_period();
  return result(kI2cBusFreed, clocks);
}

}  // namespace fw
}  // namespace gyro
