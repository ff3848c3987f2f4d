// gyro_drift.ino: the Arduino Nano + MPU6050 firmware of gyro-drift (the
// paper's Fig. 2, plus the extended protocol of gyro/wire.h).
//
// This file only binds the portable core (src/fw_device.h: bias estimate,
// fixed-point integrator, protocol) to the board (board_io.h: Wire at
// 400 kHz with a timeout, Serial at 115200 8N1). Everything else is in src/
// and is tested on the host (tests/firmware). Keep function bodies other
// than setup() and loop() out of this file (see board_io.h).
//
// Wiring (docs/firmware.md): MPU6050 VCC to 5V (modules with a regulator) or
// 3.3V (bare modules), GND to GND, SDA to A4, SCL to A5, AD0 to GND (0x68).
//
// Opening it in the Arduino IDE / arduino-cli: use the exported sketch folder
// (build/<preset>/firmware/sketch/gyro_drift, made by every build, or
// `cmake --build --preset dev --target gyro_firmware_sketch`): it adds
// src/gyro/wire.h and src/gyro/mpu6050_registers.h, the headers shared with
// the PC side, which live once in libgyro/include/gyro/.
#include <Wire.h>

#include "board_io.h"
#include "src/fw_device.h"

gyro::board::WireBus bus;
gyro::board::SerialOut out;
gyro::fw::Device device(bus, out);

void setup() {
  Serial.begin(gyro::board::kUartBaud);
  gyro::board::start_wire();
  device.begin(micros(), gyro::board::watchdog_reset());
  // The watchdog from here on (begin() has started the boot calibration): a
  // hang in the loop becomes a reset within about 1 s, which the next boot
  // reports in its frames' flags (kFlagWatchdogReset).
  gyro::board::start_watchdog();
}

void loop() {
  gyro::board::feed_watchdog();
  // A bounded batch, so that poll() runs however fast bytes arrive.
  for (uint8_t i = 0; i < gyro::board::kMaxBytesPerLoop && Serial.available() > 0; ++i) {
    device.on_byte(static_cast<uint8_t>(Serial.read()), micros());
  }
  device.poll(micros());
}
