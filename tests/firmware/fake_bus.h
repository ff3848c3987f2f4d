// fake_bus.h: test doubles for the firmware core's seams (fw_i2c.h,
// fw_device.h's Output), shared by the tests/firmware suites.
//   RegisterBus  a bare 128-byte register file at one address, with
//                auto-increment, a scripted GYRO_ZOUT (a queue of raw values,
//                or a constant), fault injection (no answer; SDA held low
//                until clocked free, behind the real recover_i2c_bus()) and
//                a log of writes. No noise: for tests that need exact, known data.
//   ModelBus     the shared MPU6050 model (gyro/mpu6050.h) on the same seam,
//                with the simulated time set by the test.
//   CaptureOut   collects the device's reply bytes and splits them into
//                frames with the wire decoders.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "fw_device.h"
#include "fw_i2c.h"
#include "fw_i2c_recovery.h"
#include "fw_mpu6050.h"
#include "gyro/mpu6050.h"
#include "gyro/wire.h"

namespace gyro::fw::test {

/// A register-file I2C device with exact, scripted gyro Z data.
class RegisterBus : public I2cBus {
 public:
  /// A device at `address` whose WHO_AM_I reads `who_am_i`.
  explicit RegisterBus(std::uint8_t address = kMpu6050Address, std::uint8_t who_am_i = 0x68)
      : address_(address) {
    regs_[gyro::reg(Register::who_am_i)] = who_am_i;
    regs_[gyro::reg(Register::pwr_mgmt_1)] = 0x40;  // SLEEP at power-on
  }

  bool write_registers(std::uint8_t address, std::uint8_t reg, const std::uint8_t* data,
                       std::uint8_t n) override {
    if (!ok(address)) return false;
    for (std::uint8_t i = 0; i < n; ++i) {
      const auto r = static_cast<std::uint8_t>((reg + i) & 0x7F);
      writes.emplace_back(r, data[i]);
      if (r != gyro::reg(Register::who_am_i) && !ignore_writes) regs_[r] = data[i];
    }
    return true;
  }

  bool read_registers(std::uint8_t address, std::uint8_t reg, std::uint8_t* out, std::uint8_t n) override {
    if (!ok(address)) return false;
    if (fail_reads_of >= 0 && reg == fail_reads_of) return false;
    if (reg == gyro::reg(Register::gyro_zout_h) && n == 2) {
      ++z_reads;
      std::int16_t z = z_constant;
      if (!z_queue.empty()) {
        z = z_queue.front();
        z_queue.pop_front();
      }
      const auto u = static_cast<std::uint16_t>(z);
      out[0] = static_cast<std::uint8_t>(u >> 8);
      out[1] = static_cast<std::uint8_t>(u & 0xFF);
      return true;
    }
    for (std::uint8_t i = 0; i < n; ++i) out[i] = regs_[static_cast<std::size_t>((reg + i) & 0x7F)];
    return true;
  }

  /// Frees the bus with the firmware's own recover_i2c_bus() on simulated
  /// lines: the device releases SDA after the clocks hold_sda_low() asked for.
  I2cRecovery recover() override {
    ++recoveries;
    Lines lines(*this);
    const I2cRecovery r = recover_i2c_bus(lines);
    clocks = r.clocks;
    stopped = lines.stop_seen;
    return r;
  }

  /// From now on the device holds SDA low (every transfer fails) until SCL
  /// has risen `clocks_needed` times.
  void hold_sda_low(unsigned clocks_needed) { sda_hold_clocks_ = clocks_needed; }

  /// The live value of a register.
  [[nodiscard]] std::uint8_t reg(std::uint8_t r) const { return regs_[r & 0x7F]; }
  /// Sets a register as the sensor would (e.g. an output register).
  void set_reg(std::uint8_t r, std::uint8_t v) { regs_[r & 0x7F] = v; }
  /// Sets a big-endian int16 output register pair starting at `r_h`.
  void set_reg16(std::uint8_t r_h, std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    set_reg(r_h, static_cast<std::uint8_t>(u >> 8));
    set_reg(static_cast<std::uint8_t>(r_h + 1), static_cast<std::uint8_t>(u & 0xFF));
  }

  bool responding = true;            ///< false: every transfer fails (missing sensor)
  bool ignore_writes = false;        ///< true: writes ACKed but not stored (bad part)
  int fail_reads_of = -1;            ///< a register whose reads fail (-1: none)
  std::int16_t z_constant = 0;       ///< GYRO_ZOUT when the queue is empty
  std::deque<std::int16_t> z_queue;  ///< GYRO_ZOUT values, one per read
  std::size_t z_reads = 0;           ///< GYRO_ZOUT reads so far
  std::vector<std::pair<std::uint8_t, std::uint8_t>> writes;  ///< (register, value)
  std::size_t recoveries = 0;                                 ///< recover() calls
  unsigned clocks = 0;                                        ///< SCL clocks of the last recover()
  bool stopped = false;                                       ///< the last recover() ended in a STOP

 private:
  // The two lines as the master drives them, and the device's hold on SDA.
  class Lines : public I2cLines {
   public:
    explicit Lines(RegisterBus& bus) : bus_(bus) {}
    void pull_scl_low(bool low) override {
      if (!low && scl_low_ && bus_.sda_hold_clocks_ > 0) --bus_.sda_hold_clocks_;  // a rising edge
      scl_low_ = low;
    }
    void pull_sda_low(bool low) override {
      if (!low && sda_low_ && !scl_low_) stop_seen = true;  // SDA rising, SCL high
      if (low && !scl_low_) stop_seen = false;              // a START, not a STOP
      sda_low_ = low;
    }
    bool scl_high() override { return !scl_low_; }
    bool sda_high() override { return !sda_low_ && bus_.sda_hold_clocks_ == 0; }
    void half_period() override {}
    bool stop_seen = false;

   private:
    RegisterBus& bus_;
    bool scl_low_ = false;
    bool sda_low_ = false;
  };

  [[nodiscard]] bool ok(std::uint8_t address) const {
    return responding && sda_hold_clocks_ == 0 && address == address_;
  }
  unsigned sda_hold_clocks_ = 0;
  std::uint8_t address_;
  std::array<std::uint8_t, 128> regs_{};
};

/// The shared MPU6050 model (gyro::Mpu6050) behind the I2cBus seam. The test
/// moves simulated time with set_time_us() before each device call.
class ModelBus : public I2cBus {
 public:
  explicit ModelBus(gyro::Mpu6050& model) : model_(model) {}

  /// Simulated time in us since power-on (64-bit: never wraps).
  void set_time_us(std::uint64_t t_us) { model_.advance_to_ns(t_us * 1000u); }

  bool write_registers(std::uint8_t address, std::uint8_t reg, const std::uint8_t* data,
                       std::uint8_t n) override {
    bool ok = model_.start(address, false) && model_.write_byte(reg);
    for (std::uint8_t i = 0; ok && i < n; ++i) ok = model_.write_byte(data[i]);
    model_.stop();
    return ok;
  }
  bool read_registers(std::uint8_t address, std::uint8_t reg, std::uint8_t* out, std::uint8_t n) override {
    const bool ok = model_.start(address, false) && model_.write_byte(reg) && model_.start(address, true);
    if (ok) {
      for (std::uint8_t i = 0; i < n; ++i) out[i] = model_.read_byte(i + 1 < n);
      if (reg == gyro::reg(Register::gyro_zout_h)) z_reads.push_back(model_.snapshot());
    }
    model_.stop();
    return ok && model_.responding();
  }

  /// The model never holds SDA: the bus is always idle.
  I2cRecovery recover() override {
    I2cRecovery r;
    r.status = kI2cBusIdle;
    r.clocks = 0;
    return r;
  }

  /// The model's sample (with its truth) behind every GYRO_ZOUT read.
  std::vector<gyro::Mpu6050Sample> z_reads;

 private:
  gyro::Mpu6050& model_;
};

/// Collects reply bytes; frames() splits them with gyro/wire.h.
class CaptureOut : public Output {
 public:
  void write(const std::uint8_t* data, std::size_t n) override {
    bytes.insert(bytes.end(), data, data + n);
    ++writes;
  }
  /// Records the switch: how many bytes had been written before it.
  void set_baud(std::uint32_t baud) override { baud_switches.emplace_back(baud, bytes.size()); }
  /// Splits `bytes` into frames by header (frame_size); an unknown header or
  /// a short tail ends the split and leaves `rest` non-empty.
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> frames() {
    std::vector<std::vector<std::uint8_t>> out;
    std::size_t i = 0;
    while (i < bytes.size()) {
      const std::size_t n = gyro::wire::frame_size(bytes[i]);
      if (n == 0 || i + n > bytes.size()) break;
      out.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                       bytes.begin() + static_cast<std::ptrdiff_t>(i + n));
      i += n;
    }
    rest.assign(bytes.begin() + static_cast<std::ptrdiff_t>(i), bytes.end());
    return out;
  }
  void clear() {
    bytes.clear();
    rest.clear();
    writes = 0;
  }
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint8_t> rest;
  std::size_t writes = 0;
  std::vector<std::pair<std::uint32_t, std::size_t>> baud_switches;  ///< (baud, bytes written before it)
};

}  // namespace gyro::fw::test
