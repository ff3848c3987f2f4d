// gyro/mpu6050.h: a simulated MPU6050 on an I2C bus, the register file the
// firmware and the common Arduino libraries use, driven by the seeded physics
// of gyro/sensor_model.h. Pure: no clock, no I/O, no simavr. The virtual rig
// drives it from simavr's TWI IRQs and the firmware's host tests from a fake
// bus, both through the same calls:
//
//   gyro::Mpu6050 mpu(gyro::SensorConfig{}, /*seed=*/1);
//   mpu.advance_to(0.1);                        // simulated seconds
//   mpu.start(0x68, false); mpu.write_byte(0x6B); mpu.write_byte(0x00);
//   mpu.stop();                                  // wake up (PWR_MGMT_1 = 0)
//   mpu.advance_to(0.2);
//   mpu.start(0x68, false); mpu.write_byte(0x47); // register pointer: GYRO_ZOUT_H
//   mpu.start(0x68, true);                        // repeated start, read
//   uint8_t hi = mpu.read_byte(true), lo = mpu.read_byte(false);
//   mpu.stop();
//   int16_t z_raw = static_cast<int16_t>((hi << 8) | lo);
//
// Register semantics: on each declaration (the map: gyro/mpu6050_registers.h).
#pragma once

#include <array>
#include <cstdint>

#include "gyro/mpu6050_registers.h"
#include "gyro/sensor_model.h"

namespace gyro {

/// Gyro sensitivity for FS_SEL 0..3 (+-250/500/1000/2000 deg/s), LSB per
/// deg/s (131, 65.5, 32.8, 16.4).
double gyro_lsb_per_dps(std::uint8_t fs_sel) noexcept;
/// Accelerometer sensitivity for AFS_SEL 0..3 (+-2/4/8/16 g), LSB per g
/// (16384, 8192, 4096, 2048).
double accel_lsb_per_g(std::uint8_t afs_sel) noexcept;
/// Rounds to nearest (ties away from zero) and saturates to int16.
std::int16_t quantise_int16(double lsb) noexcept;

/// One output sample as latched into the output registers: what the sensor
/// said, and the truth behind it (for the rig's --truth log and for tests).
struct Mpu6050Sample {
  std::uint64_t t_ns = 0;                 ///< simulated time of the latch, ns
  std::uint64_t index = 0;                ///< counts latches since power-on
  std::array<std::int16_t, 3> gyro_raw{}; ///< GYRO_XOUT..ZOUT, LSB
  std::array<std::int16_t, 3> accel_raw{};///< ACCEL_XOUT..ZOUT, LSB
  std::int16_t temp_raw = 0;              ///< TEMP_OUT, LSB
  std::array<double, 3> true_rate_dps{};  ///< commanded rate, deg/s
  std::array<double, 3> bias_dps{};       ///< total bias (no white noise), deg/s
  std::array<double, 3> measured_dps{};   ///< DLPF output before quantisation, deg/s
  double lsb_per_dps = 131.0;             ///< gyro sensitivity in force, LSB/(deg/s)
};

/// Counters of the bus traffic, for statistics and tests.
struct Mpu6050Counters {
  std::uint64_t transactions_acked = 0;   ///< starts addressed to us and ACKed
  std::uint64_t transactions_nacked = 0;  ///< starts addressed to us, NACKed (fault)
  std::uint64_t bytes_written = 0;        ///< data bytes written (pointer included)
  std::uint64_t bytes_read = 0;           ///< data bytes read
  std::uint64_t burst_reads = 0;          ///< read transactions (snapshots taken)
};

/// The simulated device. Not thread-safe; copyable. Its outputs are
/// big-endian (high byte at the lower address), rounded to nearest and
/// saturated at the int16 range (quantise_int16); FS_SEL and AFS_SEL (bits
/// 4:3 of GYRO_CONFIG and ACCEL_CONFIG) set their sensitivity;
/// TEMP_OUT = (T - 36.53) * 340. WHO_AM_I, INT_STATUS and the output
/// registers are read-only (writes are ACKed and ignored); the other
/// registers store what is written (CONFIG also sets the physics' DLPF;
/// CONFIG and SMPLRT_DIV restart the sample clock).
class Mpu6050 {
 public:
  /// A device at power-on (t = 0, asleep) with physics `config` and `seed`;
  /// `ad0_high` moves it to address 0x69. Power-on values: every register 0
  /// except PWR_MGMT_1 = 0x40 (SLEEP) and WHO_AM_I = 0x68; writing
  /// PWR_MGMT_1 with bit 7 (DEVICE_RESET) restores them (the bit reads
  /// back 0).
  explicit Mpu6050(SensorConfig config = {}, std::uint64_t seed = 1, bool ad0_high = false);

  // --- time -------------------------------------------------------------------
  /// Advances simulated time to t_ns, latching every output sample due on the
  /// way (one every sample_period_ns() while awake; asleep, the outputs hold
  /// their last values, all 0 after power-on). Each new sample sets
  /// INT_STATUS.DATA_RDY (bit 0). An earlier time than now is ignored.
  void advance_to_ns(std::uint64_t t_ns) noexcept;
  /// advance_to_ns for seconds (negative: 0).
  void advance_to(double t_s) noexcept;

  // --- I2C transactions (the bus master's view) -------------------------------
  /// START (or repeated START) with a 7-bit address and the direction; true
  /// when the device ACKs (our address and responding; other addresses
  /// NACK). A read start takes the burst snapshot of the 14 output bytes
  /// (0x3B..0x48) as they are now, like the real part's shadow registers,
  /// so that a multi-byte read never mixes two samples.
  bool start(std::uint8_t address7, bool read) noexcept;
  /// A byte written by the master in a write transaction; true = ACK. The
  /// first byte sets the register pointer; each further byte writes the
  /// register at the pointer, which then increments. False when no write
  /// transaction of ours is open or the device stopped responding.
  bool write_byte(std::uint8_t value) noexcept;
  /// The next byte of a read transaction: the register at the pointer, which
  /// then increments (wrapping 0x7F -> 0x00); reading INT_STATUS clears
  /// DATA_RDY. `master_ack` is the master's ACK after it (false on the last
  /// byte). Returns 0xFF (the idle bus) when no read transaction of ours is
  /// open or the device stopped responding.
  std::uint8_t read_byte(bool master_ack) noexcept;
  /// STOP: ends the transaction.
  void stop() noexcept;

  // --- direct access (tests, truth) -------------------------------------------
  /// The live value of a register (no side effect, no snapshot).
  [[nodiscard]] std::uint8_t peek(std::uint8_t address) const noexcept;
  [[nodiscard]] std::uint8_t peek(Register r) const noexcept { return peek(reg(r)); }
  /// The last latched sample.
  [[nodiscard]] const Mpu6050Sample& latest() const noexcept { return latest_; }
  /// The sample the current (or last) read transaction's snapshot holds.
  [[nodiscard]] const Mpu6050Sample& snapshot() const noexcept { return snapshot_sample_; }
  /// The physics (read-only).
  [[nodiscard]] const SensorModel& physics() const noexcept { return physics_; }
  /// Bus counters.
  [[nodiscard]] const Mpu6050Counters& counters() const noexcept { return counters_; }
  /// Sample period in force, ns: the gyro output rate (8 kHz when DLPF_CFG
  /// is 0 or 7, else 1 kHz) divided by (1 + SMPLRT_DIV).
  [[nodiscard]] std::uint64_t sample_period_ns() const noexcept;
  /// True while PWR_MGMT_1.SLEEP is set.
  [[nodiscard]] bool asleep() const noexcept;

  // --- fault injection ----------------------------------------------------------
  /// false: the device stops answering (NACKs its address and any byte of a
  /// transaction in progress) until set true.
  void set_responding(bool responding) noexcept { responding_ = responding; }
  [[nodiscard]] bool responding() const noexcept { return responding_; }

  /// The 7-bit address the device answers to.
  [[nodiscard]] std::uint8_t address() const noexcept { return address_; }

 private:
  void reset_registers() noexcept;
  void write_register(std::uint8_t address, std::uint8_t value) noexcept;
  void latch() noexcept;
  void write_outputs(const Mpu6050Sample& s, std::array<std::uint8_t, 14>& out) const noexcept;

  enum class Mode : std::uint8_t { idle, write_first, write_data, read };

  SensorModel physics_;
  std::array<std::uint8_t, 128> regs_{};
  std::array<std::uint8_t, 14> shadow_{};  // burst snapshot of 0x3B..0x48
  Mpu6050Sample latest_{};
  Mpu6050Sample snapshot_sample_{};
  Mpu6050Counters counters_{};
  std::uint64_t next_latch_ns_ = 0;
  std::uint8_t address_ = kMpu6050Address;
  std::uint8_t pointer_ = 0;
  Mode mode_ = Mode::idle;
  bool responding_ = true;
};

}  // namespace gyro
