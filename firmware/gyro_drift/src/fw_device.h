// fw_device.h: the whole firmware behaviour (paper Fig. 2 plus the extended
// protocol of gyro/wire.h), as one object with no Arduino headers: the
// sketch feeds it the received bytes and the time, and gives it an I2cBus
// and an Output; the host tests do the same with fakes.
//
// Life cycle:
//   begin(now, watchdog_reset)  free the I2C bus if a device holds SDA low
//               (fw_i2c_recovery.h), initialise the MPU6050 (fw_mpu6050.h); start the boot
//               calibration (N = 10, 5 ms: the paper's defaults) after a
//               kStartupSettleUs settling time (gyro start-up is 30 ms typ.).
//               A missing sensor does not stop the device: it stays
//               uncalibrated, flags kFlagSensorFault and keeps answering.
//               watchdog_reset (MCUSR's WDRF, read by the sketch at boot)
//               sets kFlagWatchdogReset until the next reset.
//   on_byte(b, now)  one received byte: the command parser (below).
//   poll(now)   call as often as possible (the sketch's loop()):
//               - a command whose payload did not complete within
//                 kCommandTimeoutMs of its first byte is answered
//                 Ack(kStatusTruncated) and dropped;
//               - calibrating: one sample every interval_us (a state
//                 machine: the protocol keeps answering meanwhile); when the
//                 N-th sample is in, store the time, Yaw = 0, integrate from
//                 there; a calibration started by 'C' then sends its
//                 CalibrationFrame (the boot calibration sends nothing, so a
//                 paper-mode PC only ever sees its 3-byte replies);
//               - streaming: when a slot of the rate stream is due, read Z
//                 and send it in a RateFrame (before anything else, so the
//                 slots keep their times; a slot missed because the loop
//                 was late is skipped, its seq with it);
//               - calibrated: read Z and integrate (fw_integrator.h), one
//                 step per poll, dt from the times given.
// All times are micros() values; every comparison is an unsigned
// difference, so the 71.6-minute wrap is harmless.
//
// Commands (gyro/wire.h has the bytes, docs/protocol.md the tables):
//   'R' -> PaperFrame: the yaw as binary16; NaN (kBinary16QuietNaN) while
//          calibrating, before any calibration completed, or after a sensor
//          fault (there is no trustworthy yaw then).
//   'X' -> ExtendedFrame: seq, t_us (the time of the last integration step,
//          or of the reply while no step has happened since the calibration
//          started), yaw_udeg (0 while calibrating or uncalibrated), flags.
//   'I' -> IdentityFrame: version, N and interval of the latest calibration
//          (running or done), FS_SEL, DLPF_CFG, WHO_AM_I read at the last
//          sensor initialisation (0 when unreadable), flags.
//   'Z' crc8 -> Yaw = 0 (bias kept), Ack(kStatusOk); a wrong CRC-8 is
//          Ack(kStatusBadCrc) and zeroes nothing (a stray 'Z' never zeroes a
//          running yaw). While calibrating also kStatusOk: the yaw starts
//          from 0 anyway when the bias is done.
//   'C' N interval crc8 -> Ack: kStatusBadCrc, kStatusOutOfRange (N = 0 or
//          interval outside kMinIntervalUs..kMaxIntervalUs), kStatusBusy
//          (calibrating), or kStatusOk and a calibration starts now (the
//          sensor is re-initialised, after a bus recovery, first when it had faulted); when it ends
//          a CalibrationFrame (kStatusOk with bias_sum and spread, or
//          kStatusSensorFault with zeros, after which the device is
//          uncalibrated).
//   'S' interval crc8 -> Ack('S'): kStatusBadCrc, kStatusOutOfRange
//          (interval not 0 and outside kMinIntervalUs..kMaxIntervalUs),
//          kStatusSensorFault (cannot start: the sensor has faulted), or
//          kStatusOk: interval 0 stops the stream; any other starts it (or
//          restarts it, seq from 0), slot k due (k+1) * interval after the
//          command. The stream runs beside everything else (calibration
//          included) until stopped; a failed read ends it with
//          Ack('S', kStatusSensorFault).
//   'T' -> TemperatureFrame: TEMP_OUT read now, TEMP_OUT as read with the
//          last bias sample of the latest completed calibration (boot or
//          'C': every calibration reads it once, after its N-th sample), the
//          number of calibrations completed since reset, flags.
//   'M' interval crc8 -> as 'S', but each slot burst-reads the 14 output
//          bytes (accel, TEMP_OUT, gyro) and sends an ImuFrame. One stream
//          at a time: 'M' replaces a running 'S' stream and 'S' an 'M' one.
//   'B' baud crc8 -> Ack('B'): kStatusBadCrc, kStatusOutOfRange (not
//          kBaudDefault or kBaudFast), or kStatusOk, sent at the old baud;
//          then Output::set_baud() (which drains the Ack first). At
//          kBaudFast, kBaudFallbackMs without a valid command (a known
//          command, complete, CRC right) returns the UART to kBaudDefault
//          and stops a running stream: a PC that lost the link finds the
//          device at the speed it starts with.
//   any other byte -> Ack(that byte, kStatusUnknownCommand), at most one
//          such Ack per kUnknownAckIntervalUs (the others go unanswered), so
//          a flood of unknown bytes gets back far less than it sends and
//          never fills the UART's transmit buffer.
// An I2C failure while integrating sets kFlagSensorFault (sticky until a
// recalibration re-initialises the sensor) and skips that step.
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_DEVICE_H
#define GYRO_FW_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "fw_bias.h"
#include "fw_i2c.h"
#include "fw_integrator.h"
#include "fw_mpu6050.h"
#include "gyro/wire.h"

namespace gyro {
namespace fw {

/// Where the device's reply bytes go (the UART on the Nano).
class Output {
 public:
  /// Sends `n` bytes (one whole frame). May block while the UART drains.
  virtual void write(const uint8_t* data, size_t n) = 0;
  /// Switches the UART to `baud` (8N1) after every byte written so far has
  /// left the line (so an Ack written before goes out at the old baud).
  virtual void set_baud(uint32_t baud) = 0;

 protected:
  ~Output() {}
};

/// The firmware; see the file comment.
class Device {
 public:
  /// Time between begin() and the first boot calibration sample (us).
  static const uint32_t kStartupSettleUs = 100000;
  /// Shortest time between two Acks of unknown bytes (us).
  static const uint32_t kUnknownAckIntervalUs = 50000;

  /// A device on `bus` answering through `out`, with the sensor settings
  /// `config`. Does no I/O until begin().
  Device(I2cBus& bus, Output& out, const Mpu6050Config& config = kDefaultMpu6050Config);

  /// Initialises the sensor and schedules the boot calibration with the
  /// paper's defaults (wire::kDefaultSamples, wire::kDefaultIntervalUs).
  /// `watchdog_reset`: the reset that started this run was the watchdog's.
  void begin(uint32_t now_us, bool watchdog_reset = false);

  /// Handles one received byte that arrived at `now_us`.
  void on_byte(uint8_t byte, uint32_t now_us);

  /// Runs the timers, the calibration state machine and one integration
  /// step; call continuously.
  void poll(uint32_t now_us);

  /// The kFlag* bits as sent in ExtendedFrame and IdentityFrame.
  uint8_t flags() const;
  /// True while a bias estimate runs.
  bool calibrating() const { return calibrating_; }
  /// The integrator (for tests and diagnostics).
  const Integrator& integrator() const { return integrator_; }
  /// The bias estimator of the latest calibration.
  const BiasEstimator& bias() const { return bias_; }
  /// The UART's baud now (wire::kBaudDefault after reset).
  uint32_t baud() const { return baud_; }

 private:
  void dispatch(uint8_t command, uint32_t now_us);
  void handle_calibrate_command(uint32_t now_us);
  void handle_stream_command(bool imu, uint32_t now_us);
  void handle_zero_command(uint32_t now_us);
  void handle_baud_command(uint32_t now_us);
  void send_temperature();
  void note_valid_command(uint32_t now_us);
  bool poll_baud_fallback(uint32_t now_us);
  void send_unknown_ack(uint8_t byte, uint32_t now_us);
  bool poll_stream(uint32_t now_us);
  void start_calibration(uint16_t samples, uint16_t interval_us, uint32_t first_sample_us, bool report);
  void finish_calibration(uint8_t status, uint32_t now_us);
  void init_sensor();
  void send_ack(uint8_t command, uint8_t status);
  /// Encodes a frame (`size` bytes, its kXxxFrameSize) and writes it out.
  template <typename Frame>
  void send_frame(const Frame& f, size_t size) {
    uint8_t buf[wire::kMaxFrameSize];
    wire::encode(f, buf);
    out_.write(buf, size);
  }
  void send_paper();
  void send_extended(uint32_t now_us);
  void send_identity();

  I2cBus& bus_;
  Output& out_;
  Mpu6050 sensor_;
  Mpu6050Config config_;
  BiasEstimator bias_;
  Integrator integrator_;

  // Command parser: the bytes of a command being received.
  uint8_t pending_[wire::kMaxCommandSize];
  uint8_t pending_len_;
  uint8_t pending_size_;
  uint32_t pending_start_us_;

  // Calibration state machine.
  uint32_t next_sample_us_;
  uint16_t cal_samples_;
  uint16_t cal_interval_us_;
  bool calibrating_;
  bool report_calibration_;

  bool calibrated_;
  bool sensor_fault_;
  bool watchdog_reset_;
  uint16_t seq_;

  // Rate limit of the Acks of unknown bytes.
  bool unknown_acked_;
  uint32_t unknown_ack_us_;

  // Rate stream.
  bool streaming_;
  uint16_t stream_interval_us_;
  uint32_t next_stream_us_;
  uint16_t stream_seq_;
  bool stream_imu_;  // the running stream is 'M' (all channels), not 'S'

  // Die temperature with the latest calibration.
  int16_t cal_temp_raw_;
  uint8_t calibrations_;

  // Baud switch and its fallback.
  uint32_t baud_;
  uint32_t last_valid_us_;
};

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_DEVICE_H
