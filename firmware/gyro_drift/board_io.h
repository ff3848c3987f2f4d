// board_io.h: the Nano's side of the core's two seams (src/fw_i2c.h and
// src/fw_device.h's Output), on Arduino's Wire and Serial. The only code
// besides gyro_drift.ino that uses Arduino headers; it lives in a header
// next to the sketch (not in the .ino) so that the Arduino builder's
// prototype generator, which inserts prototypes before the first function
// body it finds in the .ino, never looks inside a class.
#ifndef GYRO_BOARD_IO_H
#define GYRO_BOARD_IO_H

#include <Arduino.h>
#include <Wire.h>

#include "src/fw_device.h"
#include "src/fw_i2c.h"

namespace gyro {
namespace board {

/// Wire's timeout for one I2C transfer, us; the TWI unit is reset when it
/// fires, so a missing sensor or a stuck bus is an error, never a hang.
const uint32_t kI2cTimeoutUs = 3000;
/// I2C clock (the MPU6050 supports 400 kHz fast mode).
const uint32_t kI2cClockHz = 400000;
/// UART speed (the paper's 115200 8N1).
const unsigned long kUartBaud = 115200;

/// I2cBus over Arduino's Wire library (call Wire.begin() first).
class WireBus : public gyro::fw::I2cBus {
 public:
  bool write_registers(uint8_t address, uint8_t reg, const uint8_t* data, uint8_t n) override {
    Wire.beginTransmission(address);
    Wire.write(reg);
    Wire.write(data, n);
    return Wire.endTransmission(true) == 0 && !timed_out();
  }
  bool read_registers(uint8_t address, uint8_t reg, uint8_t* out, uint8_t n) override {
    Wire.beginTransmission(address);
    Wire.write(reg);
    if (Wire.endTransmission(false) != 0 || timed_out()) return false;
    const uint8_t got = Wire.requestFrom(address, n, static_cast<uint8_t>(true));
    if (got != n || timed_out()) return false;
    for (uint8_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(Wire.read());
    return true;
  }

 private:
  static bool timed_out() {
    if (!Wire.getWireTimeoutFlag()) return false;
    Wire.clearWireTimeoutFlag();
    return true;
  }
};

/// Output over the UART (Serial.write blocks while its 64-byte buffer is full).
class SerialOut : public gyro::fw::Output {
 public:
  void write(const uint8_t* data, size_t n) override { Serial.write(data, n); }
};

}  // namespace board
}  // namespace gyro

#endif  // GYRO_BOARD_IO_H
