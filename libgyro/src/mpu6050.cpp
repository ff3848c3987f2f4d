// gyro/mpu6050.cpp: the simulated MPU6050 register file (see the header).
#include "gyro/mpu6050.h"

#include <cmath>
#include <utility>

namespace gyro {

namespace {

constexpr std::uint8_t kFirstOutput = reg(Register::accel_xout_h);
constexpr std::uint8_t kLastOutput = reg(Register::gyro_zout_l);
constexpr std::uint8_t kDataReady = 0x01;  // INT_STATUS.DATA_RDY_INT

bool is_output(std::uint8_t a) noexcept { return a >= kFirstOutput && a <= kLastOutput; }

void put_be16(std::array<std::uint8_t, 14>& out, std::size_t at, std::int16_t v) noexcept {
  const auto u = static_cast<std::uint16_t>(v);
  out[at] = static_cast<std::uint8_t>(u >> 8);
  out[at + 1] = static_cast<std::uint8_t>(u & 0xFFu);
}

}  // namespace

double gyro_lsb_per_dps(std::uint8_t fs_sel) noexcept {
  switch (fs_sel & 3u) {
    case 0: return 131.0;
    case 1: return 65.5;
    case 2: return 32.8;
    default: return 16.4;
  }
}

double accel_lsb_per_g(std::uint8_t afs_sel) noexcept {
  return 16384.0 / static_cast<double>(1u << (afs_sel & 3u));
}

std::int16_t quantise_int16(double lsb) noexcept {
  if (std::isnan(lsb)) return 0;
  const double r = std::round(lsb);
  if (r >= 32767.0) return 32767;
  if (r <= -32768.0) return -32768;
  return static_cast<std::int16_t>(r);
}

Mpu6050::Mpu6050(SensorConfig config, std::uint64_t seed, bool ad0_high)
    : physics_(std::move(config), seed),
      address_(static_cast<std::uint8_t>(kMpu6050Address | (ad0_high ? 1u : 0u))) {
  reset_registers();
}

void Mpu6050::reset_registers() noexcept {
  regs_.fill(0);
  regs_[reg(Register::pwr_mgmt_1)] = kPwrSleep;
  regs_[reg(Register::who_am_i)] = kMpu6050WhoAmI;
  physics_.set_dlpf(0);
  latest_ = Mpu6050Sample{};
  latest_.t_ns = physics_.now_ns();
  next_latch_ns_ = physics_.now_ns() + sample_period_ns();
}

std::uint64_t Mpu6050::sample_period_ns() const noexcept {
  const std::uint8_t dlpf = regs_[reg(Register::config)] & 7u;
  const std::uint64_t base_ns = (dlpf == 0 || dlpf == 7) ? 125'000u : 1'000'000u;
  return base_ns * (1u + regs_[reg(Register::smplrt_div)]);
}

bool Mpu6050::asleep() const noexcept { return (regs_[reg(Register::pwr_mgmt_1)] & kPwrSleep) != 0; }

void Mpu6050::advance_to_ns(std::uint64_t t_ns) noexcept {
  while (next_latch_ns_ <= t_ns) {
    physics_.advance_to_ns(next_latch_ns_);
    if (!asleep()) latch();
    next_latch_ns_ += sample_period_ns();
  }
  physics_.advance_to_ns(t_ns);
}

void Mpu6050::advance_to(double t_s) noexcept {
  if (!(t_s > 0.0)) return;
  advance_to_ns(static_cast<std::uint64_t>(std::llround(t_s * 1e9)));
}

void Mpu6050::latch() noexcept {
  Mpu6050Sample s;
  s.t_ns = physics_.now_ns();
  s.index = latest_.index + 1;
  const auto fs_sel = static_cast<std::uint8_t>((regs_[reg(Register::gyro_config)] >> kFsSelShift) & 3u);
  const auto afs_sel = static_cast<std::uint8_t>((regs_[reg(Register::accel_config)] >> kFsSelShift) & 3u);
  s.lsb_per_dps = gyro_lsb_per_dps(fs_sel);
  const double lsb_per_g = accel_lsb_per_g(afs_sel);
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(a);
    s.true_rate_dps[i] = physics_.true_rate_dps(a);
    s.bias_dps[i] = physics_.bias_dps(a);
    s.measured_dps[i] = physics_.measured_dps(a);
    s.gyro_raw[i] = quantise_int16(s.measured_dps[i] * s.lsb_per_dps);
    s.accel_raw[i] = quantise_int16(physics_.draw_accel_g(a) * lsb_per_g);
  }
  s.temp_raw = quantise_int16((physics_.temperature_c() - 36.53) * 340.0);
  latest_ = s;
  std::array<std::uint8_t, 14> out{};
  write_outputs(s, out);
  for (std::size_t k = 0; k < out.size(); ++k) regs_[kFirstOutput + k] = out[k];
  regs_[reg(Register::int_status)] |= kDataReady;
}

void Mpu6050::write_outputs(const Mpu6050Sample& s, std::array<std::uint8_t, 14>& out) const noexcept {
  put_be16(out, 0, s.accel_raw[0]);
  put_be16(out, 2, s.accel_raw[1]);
  put_be16(out, 4, s.accel_raw[2]);
  put_be16(out, 6, s.temp_raw);
  put_be16(out, 8, s.gyro_raw[0]);
  put_be16(out, 10, s.gyro_raw[1]);
  put_be16(out, 12, s.gyro_raw[2]);
}

bool Mpu6050::start(std::uint8_t address7, bool read) noexcept {
  if ((address7 & 0x7Fu) != address_) {
    mode_ = Mode::idle;
    return false;
  }
  if (!responding_) {
    ++counters_.transactions_nacked;
    mode_ = Mode::idle;
    return false;
  }
  ++counters_.transactions_acked;
  if (read) {
    mode_ = Mode::read;
    for (std::size_t k = 0; k < shadow_.size(); ++k) shadow_[k] = regs_[kFirstOutput + k];
    snapshot_sample_ = latest_;
    ++counters_.burst_reads;
  } else {
    mode_ = Mode::write_first;
  }
  return true;
}

bool Mpu6050::write_byte(std::uint8_t value) noexcept {
  if (!responding_) {
    mode_ = Mode::idle;
    return false;
  }
  switch (mode_) {
    case Mode::write_first:
      pointer_ = static_cast<std::uint8_t>(value & 0x7Fu);
      mode_ = Mode::write_data;
      ++counters_.bytes_written;
      return true;
    case Mode::write_data:
      write_register(pointer_, value);
      pointer_ = static_cast<std::uint8_t>((pointer_ + 1u) & 0x7Fu);
      ++counters_.bytes_written;
      return true;
    default: return false;
  }
}

std::uint8_t Mpu6050::read_byte(bool master_ack) noexcept {
  if (!responding_ || mode_ != Mode::read) return 0xFF;
  const std::uint8_t a = pointer_;
  std::uint8_t value = is_output(a) ? shadow_[static_cast<std::size_t>(a - kFirstOutput)] : regs_[a];
  if (a == reg(Register::int_status)) regs_[a] = 0;  // cleared by reading
  pointer_ = static_cast<std::uint8_t>((pointer_ + 1u) & 0x7Fu);
  ++counters_.bytes_read;
  if (!master_ack) mode_ = Mode::idle;  // the master ends the read
  return value;
}

void Mpu6050::stop() noexcept { mode_ = Mode::idle; }

std::uint8_t Mpu6050::peek(std::uint8_t address) const noexcept { return regs_[address & 0x7Fu]; }

void Mpu6050::write_register(std::uint8_t address, std::uint8_t value) noexcept {
  const bool was_asleep = asleep();
  switch (address) {
    case reg(Register::who_am_i):
    case reg(Register::int_status): return;  // read-only
    case reg(Register::pwr_mgmt_1):
      if ((value & kPwrDeviceReset) != 0) {
        reset_registers();
        return;
      }
      regs_[address] = value;
      if (was_asleep && !asleep()) next_latch_ns_ = physics_.now_ns() + sample_period_ns();
      return;
    case reg(Register::config):
      regs_[address] = value;
      physics_.set_dlpf(static_cast<std::uint8_t>(value & 7u));
      next_latch_ns_ = physics_.now_ns() + sample_period_ns();
      return;
    case reg(Register::smplrt_div):
      regs_[address] = value;
      next_latch_ns_ = physics_.now_ns() + sample_period_ns();
      return;
    default:
      if (is_output(address)) return;  // read-only
      regs_[address] = value;
      return;
  }
}

}  // namespace gyro
