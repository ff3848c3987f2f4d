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
#include <avr/io.h>
#include <avr/wdt.h>

#include "src/fw_device.h"
#include "src/fw_i2c.h"
#include "src/fw_i2c_recovery.h"

namespace gyro {
namespace board {

/// Wire's timeout for one I2C transfer, us; the TWI unit is reset when it
/// fires, so a missing sensor or a stuck bus is an error, never a hang.
const uint32_t kI2cTimeoutUs = 3000;
/// I2C clock (the MPU6050 supports 400 kHz fast mode).
const uint32_t kI2cClockHz = 400000;
/// UART speed after reset (the paper's 115200 8N1); the 'B' command
/// switches to wire::kBaudFast and back (SerialOut::set_baud).
const unsigned long kUartBaud = gyro::wire::kBaudDefault;
/// Received bytes handled per loop() pass before poll() runs.
const uint8_t kMaxBytesPerLoop = 16;

// --- reset cause and watchdog --------------------------------------------------
// MCUSR says why the chip reset, but only until someone clears it, and a
// watchdog reset leaves the watchdog running (at its shortest period) until
// it is disabled. So both happen in .init3, before the C++ runtime and
// setup(). optiboot (the Nano's bootloader since 2018) clears MCUSR itself
// and hands its value over in r2; .init2 does not touch r2, so when MCUSR
// reads 0 the bootloader's copy is used. The value lives in .noinit: .bss
// is cleared after .init3.
uint8_t g_reset_flags __attribute__((section(".noinit")));

void save_reset_flags() __attribute__((naked, used, section(".init3")));
void save_reset_flags() {
  uint8_t from_bootloader;
  __asm__ __volatile__("mov %0, r2" : "=r"(from_bootloader));
  const uint8_t mcusr = MCUSR;
  g_reset_flags = mcusr != 0 ? mcusr : from_bootloader;
  MCUSR = 0;
  wdt_disable();
}

/// True when the reset that started this run was the watchdog's.
inline bool watchdog_reset() { return (g_reset_flags & _BV(WDRF)) != 0; }
/// About 1 s: far above the loop's longest pass (a few ms), well below
/// what a PC waits before it calls the device gone.
inline void start_watchdog() { wdt_enable(WDTO_1S); }
/// Called by every loop() pass.
inline void feed_watchdog() { wdt_reset(); }

/// Wire on, at the firmware's clock and timeout.
inline void start_wire() {
  Wire.begin();
  Wire.setClock(kI2cClockHz);
  Wire.setWireTimeout(kI2cTimeoutUs, true);
}

/// SDA (A4 = PC4) and SCL (A5 = PC5) as open-drain lines with the TWI unit
/// off: low = PORT 0 then output; released = input, then the internal
/// pull-up (Wire's own setting). That order never drives a line high.
class PinLines : public gyro::fw::I2cLines {
 public:
  void pull_scl_low(bool low) override { pull(_BV(PC5), low); }
  void pull_sda_low(bool low) override { pull(_BV(PC4), low); }
  bool scl_high() override { return (PINC & _BV(PC5)) != 0; }
  bool sda_high() override { return (PINC & _BV(PC4)) != 0; }
  void half_period() override { delayMicroseconds(5); }

 private:
  static void pull(uint8_t bit, bool low) {
    if (low) {
      PORTC &= static_cast<uint8_t>(~bit);
      DDRC |= bit;
    } else {
      DDRC &= static_cast<uint8_t>(~bit);
      PORTC |= bit;
    }
  }
};

/// I2cBus over Arduino's Wire library (call start_wire() first).
class WireBus : public gyro::fw::I2cBus {
 public:
  gyro::fw::I2cRecovery recover() override {
    Wire.end();  // the TWI unit lets go of the pins
    PinLines lines;
    const gyro::fw::I2cRecovery r = gyro::fw::recover_i2c_bus(lines);
    start_wire();
    return r;
  }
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
  /// flush() waits until the last byte has left the shift register, so
  /// what was written goes out at the old baud; begin() keeps the receive
  /// buffer (it only sets UBRR0, U2X0 and the enables). At 500000 the
  /// core picks U2X with UBRR0 = 3: exactly 500000 at 16 MHz.
  void set_baud(uint32_t baud) override {
    Serial.flush();
    Serial.begin(baud);
  }
};

}  // namespace board
}  // namespace gyro

#endif  // GYRO_BOARD_IO_H
