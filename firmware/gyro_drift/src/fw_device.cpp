// fw_device.cpp: see fw_device.h.
#include "fw_device.h"

#include "fw_version.h"

namespace gyro {
namespace fw {

namespace {
const uint32_t kCommandTimeoutUs = static_cast<uint32_t>(wire::kCommandTimeoutMs) * 1000u;

// True when time `t` has been reached at `now` (both micros(); valid while
// they are less than 2^31 us = 35 minutes apart).
bool reached(uint32_t now, uint32_t t) { return static_cast<int32_t>(now - t) >= 0; }
}  // namespace

const uint32_t Device::kStartupSettleUs;
const uint32_t Device::kUnknownAckIntervalUs;

Device::Device(I2cBus& bus, Output& out, const Mpu6050Config& config)
    : bus_(bus),
      out_(out),
      sensor_(bus),
      config_(config),
      pending_len_(0),
      pending_size_(0),
      pending_start_us_(0),
      next_sample_us_(0),
      cal_samples_(wire::kDefaultSamples),
      cal_interval_us_(wire::kDefaultIntervalUs),
      calibrating_(false),
      report_calibration_(false),
      calibrated_(false),
      sensor_fault_(false),
      watchdog_reset_(false),
      seq_(0),
      unknown_acked_(false),
      unknown_ack_us_(0),
      streaming_(false),
      stream_interval_us_(0),
      next_stream_us_(0),
      stream_seq_(0),
      stream_imu_(false),
      cal_temp_raw_(wire::kTempNotRead),
      calibrations_(0),
      baud_(wire::kBaudDefault),
      last_valid_us_(0) {
  for (size_t i = 0; i < wire::kMaxCommandSize; ++i) pending_[i] = 0;
}

void Device::init_sensor() {
  // A sensor left mid-byte (by a reset, or a glitch) holds SDA low and no
  // transfer can start until it is clocked free.
  if (bus_.recover().status == kI2cBusStuck) {
    sensor_fault_ = true;
    return;
  }
  sensor_fault_ = sensor_.begin(config_) != kMpu6050Ok;
}

void Device::begin(uint32_t now_us, bool watchdog_reset) {
  watchdog_reset_ = watchdog_reset;
  init_sensor();
  start_calibration(wire::kDefaultSamples, wire::kDefaultIntervalUs, now_us + kStartupSettleUs, false);
}

uint8_t Device::flags() const {
  uint8_t f = 0;
  if (calibrating_) f = static_cast<uint8_t>(f | wire::kFlagCalibrating);
  if (sensor_fault_) f = static_cast<uint8_t>(f | wire::kFlagSensorFault);
  if (calibrated_ && !calibrating_ && integrator_.saturated()) {
    f = static_cast<uint8_t>(f | wire::kFlagYawSaturated);
  }
  if (!calibrated_) f = static_cast<uint8_t>(f | wire::kFlagUncalibrated);
  if (streaming_) f = static_cast<uint8_t>(f | wire::kFlagStreaming);
  if (watchdog_reset_) f = static_cast<uint8_t>(f | wire::kFlagWatchdogReset);
  return f;
}

// --- calibration ----------------------------------------------------------------

void Device::start_calibration(uint16_t samples, uint16_t interval_us, uint32_t first_sample_us,
                               bool report) {
  cal_samples_ = samples;
  cal_interval_us_ = interval_us;
  report_calibration_ = report;
  calibrated_ = false;
  calibrating_ = true;
  bias_.start(samples);
  next_sample_us_ = first_sample_us;
  if (sensor_fault_) finish_calibration(wire::kStatusSensorFault, first_sample_us);
}

void Device::finish_calibration(uint8_t status, uint32_t now_us) {
  calibrating_ = false;
  const bool ok = status == wire::kStatusOk;
  calibrated_ = ok;
  if (ok) {
    // "store the time": the first dt of equation (3) starts here.
    integrator_.reset(bias_.sum(), bias_.samples(), now_us, config_.fs_sel);
  }
  if (!report_calibration_) return;
  wire::CalibrationFrame f;
  f.status = status;
  f.samples = cal_samples_;
  f.interval_us = cal_interval_us_;
  f.bias_sum = ok ? bias_.sum() : 0;
  f.spread_mlsb = ok ? bias_.spread_mlsb() : 0;
  send_frame(f, wire::kCalibrationFrameSize);
}

// --- main loop ------------------------------------------------------------------

void Device::poll(uint32_t now_us) {
  if (pending_len_ != 0 && now_us - pending_start_us_ > kCommandTimeoutUs) {
    const uint8_t command = pending_[0];
    pending_len_ = 0;
    send_ack(command, wire::kStatusTruncated);
  }
  if (poll_baud_fallback(now_us)) return;
  if (poll_stream(now_us)) return;

  if (calibrating_) {
    if (!reached(now_us, next_sample_us_)) return;
    int16_t raw = 0;
    if (!sensor_.read_gyro_z(raw)) {
      sensor_fault_ = true;
      finish_calibration(wire::kStatusSensorFault, now_us);
      return;
    }
    if (bias_.add(raw)) {
      // The die temperature with the bias (the bias moves with it).
      int16_t temp = 0;
      if (!sensor_.read_temperature(temp)) {
        sensor_fault_ = true;
        finish_calibration(wire::kStatusSensorFault, now_us);
        return;
      }
      cal_temp_raw_ = temp;
      ++calibrations_;
      finish_calibration(wire::kStatusOk, now_us);
      return;
    }
    // Fixed spacing on average; after a stall, resume one interval from now
    // instead of bursting samples to catch up.
    next_sample_us_ += cal_interval_us_;
    if (reached(now_us, next_sample_us_)) next_sample_us_ = now_us + cal_interval_us_;
    return;
  }

  if (!calibrated_ || sensor_fault_) return;
  int16_t raw = 0;
  if (!sensor_.read_gyro_z(raw)) {
    sensor_fault_ = true;
    return;
  }
  integrator_.step(raw, now_us);
}

// One slot of the rate stream when it is due; true when it took this poll.
bool Device::poll_stream(uint32_t now_us) {
  if (!streaming_ || !reached(now_us, next_stream_us_)) return false;
  // Late by whole intervals (a long I2C transaction, a burst of commands):
  // skip those slots, so seq keeps counting time.
  while (reached(now_us, next_stream_us_ + stream_interval_us_)) {
    next_stream_us_ += stream_interval_us_;
    ++stream_seq_;
  }
  if (stream_imu_) {
    int16_t raw[7];
    if (!sensor_.read_outputs(raw)) {
      sensor_fault_ = true;
      streaming_ = false;
      send_ack(wire::kCommandImuStream, wire::kStatusSensorFault);
      return true;
    }
    wire::ImuFrame f;
    f.seq = stream_seq_;
    for (uint8_t i = 0; i < 3; ++i) {
      f.accel[i] = raw[i];
      f.gyro[i] = raw[4 + i];
    }
    f.temp_raw = raw[3];
    send_frame(f, wire::kImuFrameSize);
  } else {
    int16_t raw = 0;
    if (!sensor_.read_gyro_z(raw)) {
      sensor_fault_ = true;
      streaming_ = false;
      send_ack(wire::kCommandStream, wire::kStatusSensorFault);
      return true;
    }
    wire::RateFrame f;
    f.seq = stream_seq_;
    f.raw_z = raw;
    send_frame(f, wire::kRateFrameSize);
  }
  ++stream_seq_;
  next_stream_us_ += stream_interval_us_;
  return true;
}

// --- commands -------------------------------------------------------------------

void Device::on_byte(uint8_t byte, uint32_t now_us) {
  if (pending_len_ != 0) {
    if (now_us - pending_start_us_ > kCommandTimeoutUs) {
      // The old command timed out before this byte: answer it, then treat
      // this byte as the start of a new command.
      const uint8_t command = pending_[0];
      pending_len_ = 0;
      send_ack(command, wire::kStatusTruncated);
    } else {
      pending_[pending_len_] = byte;
      ++pending_len_;
      if (pending_len_ == pending_size_) {
        pending_len_ = 0;
        if (pending_[0] == wire::kCommandStream || pending_[0] == wire::kCommandImuStream) {
          handle_stream_command(pending_[0] == wire::kCommandImuStream, now_us);
        } else if (pending_[0] == wire::kCommandZero) {
          handle_zero_command(now_us);
        } else if (pending_[0] == wire::kCommandBaud) {
          handle_baud_command(now_us);
        } else {
          handle_calibrate_command(now_us);
        }
      }
      return;
    }
  }
  const size_t size = wire::command_size(byte);
  if (size == 0) {
    send_unknown_ack(byte, now_us);
  } else if (size == 1) {
    dispatch(byte, now_us);
  } else {
    pending_[0] = byte;
    pending_len_ = 1;
    pending_size_ = static_cast<uint8_t>(size);
    pending_start_us_ = now_us;
  }
}

void Device::dispatch(uint8_t command, uint32_t now_us) {
  switch (command) {
    case wire::kRequestPaper:
      send_paper();
      break;
    case wire::kRequestExtended:
      send_extended(now_us);
      break;
    case wire::kCommandIdentify:
      send_identity();
      break;
    case wire::kCommandTemperature:
      send_temperature();
      break;
    default:
      send_unknown_ack(command, now_us);
      return;
  }
  note_valid_command(now_us);
}

// --- baud -----------------------------------------------------------------------

void Device::note_valid_command(uint32_t now_us) { last_valid_us_ = now_us; }

// At the fast baud: back to the default one when the PC has been silent
// (no valid command) for kBaudFallbackMs; true when it did so.
bool Device::poll_baud_fallback(uint32_t now_us) {
  if (baud_ == wire::kBaudDefault) return false;
  if (now_us - last_valid_us_ <= static_cast<uint32_t>(wire::kBaudFallbackMs) * 1000u) return false;
  baud_ = wire::kBaudDefault;
  streaming_ = false;  // its PC is gone; a fast stream would not fit anyway
  pending_len_ = 0;    // bytes received at the wrong speed mean nothing
  out_.set_baud(baud_);
  return true;
}

void Device::handle_baud_command(uint32_t now_us) {
  if (wire::crc8(pending_, wire::kBaudCommandSize - 1) != pending_[wire::kBaudCommandSize - 1]) {
    send_ack(wire::kCommandBaud, wire::kStatusBadCrc);
    return;
  }
  note_valid_command(now_us);
  const uint32_t baud = wire::get_u32(pending_ + 1);
  if (baud != wire::kBaudDefault && baud != wire::kBaudFast) {
    send_ack(wire::kCommandBaud, wire::kStatusOutOfRange);
    return;
  }
  send_ack(wire::kCommandBaud, wire::kStatusOk);  // at the old baud: set_baud() drains it first
  baud_ = baud;
  out_.set_baud(baud);
}

void Device::send_unknown_ack(uint8_t byte, uint32_t now_us) {
  // Rate-limited: a flood (line noise, a modem probe, a wrong baud rate)
  // must neither make the device send more than it receives nor fill the
  // UART's buffer, whose write would then block the loop.
  if (unknown_acked_ && now_us - unknown_ack_us_ < kUnknownAckIntervalUs) return;
  unknown_acked_ = true;
  unknown_ack_us_ = now_us;
  send_ack(byte, wire::kStatusUnknownCommand);
}

void Device::handle_zero_command(uint32_t now_us) {
  if (wire::crc8(pending_, wire::kZeroCommandSize - 1) != pending_[wire::kZeroCommandSize - 1]) {
    send_ack(wire::kCommandZero, wire::kStatusBadCrc);
    return;
  }
  note_valid_command(now_us);
  integrator_.zero();
  send_ack(wire::kCommandZero, wire::kStatusOk);
}

void Device::handle_calibrate_command(uint32_t now_us) {
  const uint8_t command = pending_[0];
  if (wire::crc8(pending_, wire::kCalibrateCommandSize - 1) != pending_[wire::kCalibrateCommandSize - 1]) {
    send_ack(command, wire::kStatusBadCrc);
    return;
  }
  note_valid_command(now_us);
  const uint16_t samples = wire::get_u16(pending_ + 1);
  const uint16_t interval_us = wire::get_u16(pending_ + 3);
  if (samples < wire::kMinSamples || interval_us < wire::kMinIntervalUs ||
      interval_us > wire::kMaxIntervalUs) {
    send_ack(command, wire::kStatusOutOfRange);
    return;
  }
  if (calibrating_) {
    send_ack(command, wire::kStatusBusy);
    return;
  }
  send_ack(command, wire::kStatusOk);
  if (sensor_fault_) init_sensor();
  // First sample one interval from now, like every later one.
  start_calibration(samples, interval_us, now_us + interval_us, true);
}

// 'S' and 'M' (same layout).
static_assert(wire::kStreamCommandSize == wire::kImuStreamCommandSize, "'S' and 'M' share a parser");
void Device::handle_stream_command(bool imu, uint32_t now_us) {
  const uint8_t command = pending_[0];
  if (wire::crc8(pending_, wire::kStreamCommandSize - 1) != pending_[wire::kStreamCommandSize - 1]) {
    send_ack(command, wire::kStatusBadCrc);
    return;
  }
  note_valid_command(now_us);
  const uint16_t interval_us = wire::get_u16(pending_ + 1);
  if (interval_us == 0) {
    streaming_ = false;
    send_ack(command, wire::kStatusOk);
    return;
  }
  if (interval_us < wire::kMinIntervalUs || interval_us > wire::kMaxIntervalUs) {
    send_ack(command, wire::kStatusOutOfRange);
    return;
  }
  if (sensor_fault_) {
    send_ack(command, wire::kStatusSensorFault);
    return;
  }
  send_ack(command, wire::kStatusOk);
  streaming_ = true;
  stream_imu_ = imu;
  stream_interval_us_ = interval_us;
  stream_seq_ = 0;
  next_stream_us_ = now_us + interval_us;
}

// --- replies --------------------------------------------------------------------

void Device::send_ack(uint8_t command, uint8_t status) {
  wire::AckFrame f;
  f.command = command;
  f.status = status;
  send_frame(f, wire::kAckFrameSize);
}

void Device::send_paper() {
  wire::PaperFrame f;
  const bool valid = calibrated_ && !calibrating_ && !sensor_fault_;
  f.yaw_binary16 = valid ? wire::binary16_from_float(integrator_.yaw_deg()) : wire::kBinary16QuietNaN;
  send_frame(f, wire::kPaperFrameSize);
}

void Device::send_extended(uint32_t now_us) {
  wire::ExtendedFrame f;
  f.seq = seq_;
  ++seq_;
  const bool integrating = calibrated_ && !calibrating_;
  f.t_us = integrating && integrator_.steps() != 0 ? integrator_.last_us() : now_us;
  f.yaw_udeg = integrating ? integrator_.yaw_udeg() : 0;
  f.flags = flags();
  send_frame(f, wire::kExtendedFrameSize);
}

void Device::send_temperature() {
  wire::TemperatureFrame f;
  f.cal_temp_raw = cal_temp_raw_;
  f.temp_raw = wire::kTempNotRead;
  if (!sensor_fault_) {
    int16_t t = 0;
    if (sensor_.read_temperature(t)) {
      f.temp_raw = t;
    } else {
      sensor_fault_ = true;
    }
  }
  f.calibrations = calibrations_;
  f.flags = flags();
  send_frame(f, wire::kTemperatureFrameSize);
}

void Device::send_identity() {
  wire::IdentityFrame f;
  f.fw_major = kVersionMajor;
  f.fw_minor = kVersionMinor;
  f.fw_patch = kVersionPatch;
  f.samples = cal_samples_;
  f.interval_us = cal_interval_us_;
  f.fs_sel = config_.fs_sel;
  f.dlpf_cfg = config_.dlpf_cfg;
  f.who_am_i = sensor_.who_am_i();
  f.flags = flags();
  send_frame(f, wire::kIdentityFrameSize);
}

}  // namespace fw
}  // namespace gyro
