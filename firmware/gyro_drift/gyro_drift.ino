// gyro_drift.ino: the Arduino Nano + MPU6050 firmware of gyro-drift (the
// paper's Fig. 2, plus the extended protocol of gyro/wire.h).
//
// This file only binds the portable core (src/fw_device.h: bias estimate,
// fixed-point integrator, protocol) to the board: Wire for I2C (400 kHz,
// with Wire's timeout so a missing or stuck sensor is reported, not waited
// for) and Serial for the PC (115200 8N1). Everything else is in src/ and is
// tested on the host (tests/firmware).
//
// Wiring (docs/firmware.md): MPU6050 VCC to 5V (modules with a regulator) or
// 3.3V (bare modules), GND to GND, SDA to A4, SCL to A5, AD0 to GND (0x68).
//
// Opening it in the Arduino IDE / arduino-cli: use the exported sketch folder
// (build/<preset>/firmware/sketch/gyro_drift, made by every build, or
// `cmake --build --preset dev --target gyro_firmware_sketch`): it adds
// src/gyro/wire.h, the protocol header shared with the PC side, which lives
// once in libgyro/include/gyro/wire.h.
#include <Wire.h>

#include "src/fw_device.h"

namespace {

// Wire's timeout for one transfer, us; the bus is reset when it fires.
const uint32_t kI2cTimeoutUs = 3000;
const uint32_t kI2cClockHz = 400000;
const unsigned long kUartBaud = 115200;

// I2cBus over Arduino's Wire library.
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

// Output over the UART.
class SerialOut : public gyro::fw::Output {
 public:
  void write(const uint8_t* data, size_t n) override { Serial.write(data, n); }
};

WireBus bus;
SerialOut out;
gyro::fw::Device device(bus, out);

}  // namespace

void setup() {
  Serial.begin(kUartBaud);
  Wire.begin();
  Wire.setClock(kI2cClockHz);
  Wire.setWireTimeout(kI2cTimeoutUs, true);
  device.begin(micros());
}

void loop() {
  while (Serial.available() > 0) {
    device.on_byte(static_cast<uint8_t>(Serial.read()), micros());
  }
  device.poll(micros());
}
