// Tests of fw_device.h: the firmware's behaviour through its protocol, on a
// register-file fake of the MPU6050 with exact, scripted data. Every command,
// every malformed command, answers while calibrating, a missing or failing
// sensor, the micros() wrap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "fake_bus.h"
#include "fw_device.h"
#include "fw_version.h"
#include "gyro/wire.h"

namespace gyro::fw {
namespace {

namespace w = gyro::wire;
using test::CaptureOut;
using test::RegisterBus;
using Frame = std::vector<std::uint8_t>;

w::AckFrame as_ack(const Frame& f) {
  w::AckFrame a{};
  EXPECT_EQ(f.size(), w::kAckFrameSize);
  EXPECT_TRUE(w::decode(f.data(), a)) << "not a valid ack frame";
  return a;
}
w::ExtendedFrame as_extended(const Frame& f) {
  w::ExtendedFrame x{};
  EXPECT_EQ(f.size(), w::kExtendedFrameSize);
  EXPECT_TRUE(w::decode(f.data(), x)) << "not a valid extended frame";
  return x;
}
w::IdentityFrame as_identity(const Frame& f) {
  w::IdentityFrame x{};
  EXPECT_EQ(f.size(), w::kIdentityFrameSize);
  EXPECT_TRUE(w::decode(f.data(), x)) << "not a valid identity frame";
  return x;
}
w::CalibrationFrame as_calibration(const Frame& f) {
  w::CalibrationFrame x{};
  EXPECT_EQ(f.size(), w::kCalibrationFrameSize);
  EXPECT_TRUE(w::decode(f.data(), x)) << "not a valid calibration frame";
  return x;
}
std::uint16_t as_paper(const Frame& f) {
  w::PaperFrame p{};
  EXPECT_EQ(f.size(), w::kPaperFrameSize);
  EXPECT_TRUE(w::decode(f.data(), p)) << "not a paper frame";
  return p.yaw_binary16;
}

w::RateFrame as_rate(const Frame& f) {
  w::RateFrame r{};
  EXPECT_EQ(f.size(), w::kRateFrameSize);
  EXPECT_TRUE(w::decode(f.data(), r)) << "not a valid rate frame";
  return r;
}

class FwDevice : public ::testing::Test {
 protected:
  // From begin() to the poll that takes the 10th boot sample (the first one
  // is taken kStartupSettleUs after begin(), then one every 5 ms).
  static constexpr std::uint32_t kBootLastSampleUs = Device::kStartupSettleUs + 9 * 5000;
  static constexpr std::uint32_t kBootDoneUs = kBootLastSampleUs + 5000;

  explicit FwDevice(std::uint32_t start_us = 1000) : start(start_us), now(start_us) {}

  // Polls every `step_us` for `us` microseconds.
  void advance(std::uint32_t us, std::uint32_t step_us = 1000) {
    for (std::uint32_t done = 0; done < us; done += step_us) {
      now += step_us;
      dev.poll(now);
    }
  }
  void send(std::initializer_list<std::uint8_t> bytes) {
    for (auto b : bytes) dev.on_byte(b, now);
  }
  void send_stream(std::uint16_t interval_us) {
    std::uint8_t cmd[w::kStreamCommandSize];
    w::encode_stream_command(interval_us, cmd);
    for (auto b : cmd) dev.on_byte(b, now);
  }
  void send_zero() {
    std::uint8_t cmd[w::kZeroCommandSize];
    w::encode_zero_command(cmd);
    for (auto b : cmd) dev.on_byte(b, now);
  }
  void send_calibrate(std::uint16_t samples, std::uint16_t interval_us) {
    std::uint8_t cmd[w::kCalibrateCommandSize];
    w::encode_calibrate_command(samples, interval_us, cmd);
    for (auto b : cmd) dev.on_byte(b, now);
  }
  // The frames sent since the last take(); fails on trailing garbage.
  std::vector<Frame> take() {
    auto f = out.frames();
    EXPECT_TRUE(out.rest.empty()) << "bytes that are no frame";
    out.clear();
    return f;
  }
  Frame take_one() {
    auto f = take();
    EXPECT_EQ(f.size(), 1u);
    return f.empty() ? Frame{} : f.front();
  }
  // Boots and runs the boot calibration (10 samples, 5 ms) to its end.
  void boot(std::int16_t z = 0) {
    bus.z_constant = z;
    dev.begin(now);
    advance(kBootDoneUs + 1000);
    ASSERT_FALSE(dev.calibrating());
    ASSERT_EQ(dev.flags(), 0) << "calibrated, no fault";
  }

  RegisterBus bus;
  CaptureOut out;
  Device dev{bus, out};
  std::uint32_t start;  // the time of begin()
  std::uint32_t now;
};

// --- start-up -------------------------------------------------------------------

TEST_F(FwDevice, BeginConfiguresTheSensor) {
  dev.begin(now);
  EXPECT_EQ(bus.reg(reg(Register::pwr_mgmt_1)), 0x03) << "awake, PLL with Z gyro";
  EXPECT_EQ(bus.reg(reg(Register::config)), 2) << "DLPF_CFG 2 (98 Hz)";
  EXPECT_EQ(bus.reg(reg(Register::smplrt_div)), 0) << "1 kHz output";
  EXPECT_EQ(bus.reg(reg(Register::gyro_config)), 0) << "+-250 deg/s";
  EXPECT_TRUE(dev.calibrating());
  EXPECT_EQ(dev.flags(), w::kFlagCalibrating | w::kFlagUncalibrated);
  EXPECT_TRUE(take().empty()) << "the device speaks only when asked";
}

TEST_F(FwDevice, IdentifyReportsVersionSettingsAndSensor) {
  dev.begin(now);
  send({w::kCommandIdentify});
  const auto id = as_identity(take_one());
  const std::string version =
      std::to_string(id.fw_major) + "." + std::to_string(id.fw_minor) + "." + std::to_string(id.fw_patch);
  EXPECT_EQ(version, GYRO_PROJECT_VERSION) << "fw_version.h must follow the project version";
  EXPECT_EQ(id.samples, w::kDefaultSamples);
  EXPECT_EQ(id.interval_us, w::kDefaultIntervalUs);
  EXPECT_EQ(id.fs_sel, 0);
  EXPECT_EQ(id.dlpf_cfg, 2);
  EXPECT_EQ(id.who_am_i, 0x68);
  EXPECT_EQ(id.flags, w::kFlagCalibrating | w::kFlagUncalibrated);
}

TEST_F(FwDevice, BootCalibrationSamplesEvery5msAfterSettlingAndSendsNothing) {
  bus.z_queue = {140, 150, 145, 151, 146, 139, 155, 147, 148, 149};  // sum 1470
  bus.z_constant = 1000;                                             // never read during the boot calibration
  dev.begin(now);
  advance(Device::kStartupSettleUs - 1000);
  EXPECT_EQ(bus.z_reads, 0u) << "no sample while the sensor settles";
  advance(9 * 5000 + 1000);
  EXPECT_EQ(bus.z_reads, 10u) << "samples at 0, 5, ..., 45 ms after settling";
  EXPECT_TRUE(dev.calibrating() == false);
  EXPECT_EQ(dev.bias().sum(), 1470);
  EXPECT_EQ(dev.integrator().bias_sum(), 1470);
  EXPECT_EQ(dev.integrator().samples(), 10);
  EXPECT_TRUE(take().empty()) << "the boot calibration is silent (paper mode)";
}

// --- paper mode -----------------------------------------------------------------

TEST_F(FwDevice, PaperRequestWhileCalibratingIsNaN) {
  dev.begin(now);
  send({w::kRequestPaper});
  EXPECT_EQ(as_paper(take_one()), w::kBinary16QuietNaN);
}

TEST_F(FwDevice, PaperRequestReturnsTheYawAsBinary16) {
  boot(131 + 131);                 // bias 262 LSB
  bus.z_constant = 262 + 131 * 2;  // +2 deg/s relative to the bias
  advance(1000000);
  send({w::kRequestPaper});
  const float yaw = w::float_from_binary16(as_paper(take_one()));
  EXPECT_NEAR(yaw, 2.0f, 0.002f) << "2 deg/s for 1 s";
  // Exactly the binary16 of the integrator's yaw.
  send({w::kRequestPaper});
  EXPECT_EQ(as_paper(take_one()), w::binary16_from_float(dev.integrator().yaw_deg()));
}

TEST_F(FwDevice, YawFollowsEquationsTwoToFourWithExactBias) {
  bus.z_queue = {140, 150, 145, 151, 146, 139, 155, 147, 148, 149};  // bias 147.0
  bus.z_constant = 150;  // after the bias samples: 3 LSB above the bias
  dev.begin(now);
  advance(kBootDoneUs);
  ASSERT_FALSE(dev.calibrating());
  advance(2000000, 500);
  // 3 LSB / 131 for the time since the 10th sample ("store the time").
  const std::uint32_t integrated_us = now - (start + kBootLastSampleUs);
  EXPECT_EQ(dev.integrator().yaw_udeg(), static_cast<std::int32_t>(std::llround(3.0L / 131 * integrated_us)));
}

// --- extended request -------------------------------------------------------------

TEST_F(FwDevice, ExtendedFrameCarriesSeqTimeYawAndFlags) {
  boot(131);
  bus.z_constant = 131 + 13;
  advance(10000);
  send({w::kRequestExtended});
  const auto a = as_extended(take_one());
  EXPECT_EQ(a.seq, 0);
  EXPECT_EQ(a.t_us, now) << "time of the last integration step";
  EXPECT_EQ(a.yaw_udeg, dev.integrator().yaw_udeg());
  EXPECT_NE(a.yaw_udeg, 0);
  EXPECT_EQ(a.flags, 0);
  advance(3000);
  send({w::kRequestExtended, w::kRequestExtended});
  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(as_extended(frames[0]).seq, 1);
  EXPECT_EQ(as_extended(frames[1]).seq, 2);
  EXPECT_GT(as_extended(frames[1]).yaw_udeg, a.yaw_udeg);
}

TEST_F(FwDevice, ExtendedWhileCalibratingFlagsItWithZeroYaw) {
  dev.begin(now);
  advance(5000);
  send({w::kRequestExtended});
  const auto a = as_extended(take_one());
  EXPECT_EQ(a.flags, w::kFlagCalibrating | w::kFlagUncalibrated);
  EXPECT_EQ(a.yaw_udeg, 0);
  EXPECT_EQ(a.t_us, now) << "no integration step yet: the reply's time";
}

TEST_F(FwDevice, ExtendedRequestFlagsSaturation) {
  boot(0);
  bus.z_constant = 32767;  // 250 deg/s: 2147 deg after 8.6 s
  advance(9000000, 10000);
  send({w::kRequestExtended});
  const auto a = as_extended(take_one());
  EXPECT_EQ(a.yaw_udeg, 2147483647);
  EXPECT_EQ(a.flags, w::kFlagYawSaturated);
}

// --- zero ---------------------------------------------------------------------------

TEST_F(FwDevice, ZeroResetsTheYawAndKeepsTheBias) {
  boot(100);
  bus.z_constant = 100 + 131;
  advance(1000000);
  EXPECT_NEAR(dev.integrator().yaw_udeg(), 1000000, 1);
  send_zero();
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandZero);
  EXPECT_EQ(a.status, w::kStatusOk);
  EXPECT_EQ(dev.integrator().yaw_udeg(), 0);
  advance(500000);
  EXPECT_NEAR(dev.integrator().yaw_udeg(), 500000, 1);
  EXPECT_EQ(dev.integrator().bias_sum(), 1000);
}

TEST_F(FwDevice, ZeroWhileCalibratingIsAcknowledged) {
  dev.begin(now);
  send_zero();
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  EXPECT_TRUE(dev.calibrating());
}

// A stray 'Z' (line noise, a modem probe's "ATZ") must not zero a running
// campaign's yaw: without its CRC-8 it is refused, and said so.
TEST_F(FwDevice, StrayZeroWithoutItsCrcDoesNotZeroTheYaw) {
  boot(0);
  bus.z_constant = 131;
  advance(1000000);
  const std::int32_t before = dev.integrator().yaw_udeg();
  ASSERT_NEAR(before, 1000000, 1);
  send({w::kCommandZero, w::kRequestExtended});  // 'Z' then a request: the 'X' is its (wrong) CRC
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandZero);
  EXPECT_EQ(a.status, w::kStatusBadCrc);
  EXPECT_EQ(dev.integrator().yaw_udeg(), before);
  send({w::kCommandZero});  // a lone 'Z': truncated after 50 ms
  advance(w::kCommandTimeoutMs * 1000u + 1000u);
  const auto t = as_ack(take_one());
  EXPECT_EQ(t.command, w::kCommandZero);
  EXPECT_EQ(t.status, w::kStatusTruncated);
  EXPECT_GT(dev.integrator().yaw_udeg(), before) << "still integrating, never zeroed";
}

// --- recalibrate ----------------------------------------------------------------------

TEST_F(FwDevice, RecalibrateAcksThenReportsTheEstimate) {
  boot(0);
  const std::int16_t xs[] = {10, 12, 14, 16};  // sum 52, sd 2.5819889 LSB
  for (auto x : xs) bus.z_queue.push_back(x);
  bus.z_constant = 13;
  send_calibrate(4, 2000);
  const auto ack = as_ack(take_one());
  EXPECT_EQ(ack.command, w::kCommandCalibrate);
  EXPECT_EQ(ack.status, w::kStatusOk);
  EXPECT_TRUE(dev.calibrating());
  const std::size_t reads_before = bus.z_reads;
  advance(7000);
  EXPECT_EQ(bus.z_reads - reads_before, 3u) << "samples at 2, 4, 6 ms";
  EXPECT_TRUE(take().empty());
  advance(1000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.status, w::kStatusOk);
  EXPECT_EQ(cal.samples, 4);
  EXPECT_EQ(cal.interval_us, 2000);
  EXPECT_EQ(cal.bias_sum, 52);
  EXPECT_EQ(cal.spread_mlsb, 2581u);
  EXPECT_FALSE(dev.calibrating());
  EXPECT_EQ(dev.integrator().yaw_udeg(), 0) << "Yaw(0) = 0 after a calibration";
  send({w::kCommandIdentify});
  const auto id = as_identity(take_one());
  EXPECT_EQ(id.samples, 4);
  EXPECT_EQ(id.interval_us, 2000);
  EXPECT_EQ(id.flags, 0);
}

TEST_F(FwDevice, RecalibrateWithOneSample) {
  boot(0);
  bus.z_queue = {-32768};
  send_calibrate(1, w::kMinIntervalUs);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(1000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.samples, 1);
  EXPECT_EQ(cal.bias_sum, -32768);
  EXPECT_EQ(cal.spread_mlsb, 0u);
}

TEST_F(FwDevice, RecalibrateWith65535SamplesAtTheExtreme) {
  boot(0);
  bus.z_constant = 32767;
  send_calibrate(65535, w::kMinIntervalUs);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(65534u * 1000u);
  EXPECT_TRUE(dev.calibrating());
  send({w::kRequestPaper});
  EXPECT_EQ(as_paper(take_one()), w::kBinary16QuietNaN) << "still calibrating";
  advance(1000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.samples, 65535);
  EXPECT_EQ(cal.bias_sum, 32767 * 65535);
  EXPECT_EQ(cal.spread_mlsb, 0u);
  bus.z_constant = 32767 - 131;  // -1 deg/s
  advance(1000000);
  EXPECT_NEAR(dev.integrator().yaw_udeg(), -1000000, 1);
}

TEST_F(FwDevice, RecalibrateWhileCalibratingIsBusy) {
  dev.begin(now);
  send_calibrate(10, 5000);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandCalibrate);
  EXPECT_EQ(a.status, w::kStatusBusy);
  advance(kBootDoneUs);
  EXPECT_FALSE(dev.calibrating()) << "the running calibration went on";
  EXPECT_TRUE(take().empty());
}

TEST_F(FwDevice, RecalibrateParametersOutOfRange) {
  boot(0);
  const std::uint16_t bad[][2] = {
      {0, 5000}, {10, w::kMinIntervalUs - 1}, {10, w::kMaxIntervalUs + 1}, {10, 0}};
  for (const auto& p : bad) {
    send_calibrate(p[0], p[1]);
    const auto a = as_ack(take_one());
    EXPECT_EQ(a.status, w::kStatusOutOfRange) << "N " << p[0] << " interval " << p[1];
    EXPECT_FALSE(dev.calibrating());
  }
  send_calibrate(w::kMaxSamples, w::kMaxIntervalUs);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk) << "the limits are inclusive";
}

TEST_F(FwDevice, RecalibrateWithBadCrcIsRefused) {
  boot(0);
  std::uint8_t cmd[w::kCalibrateCommandSize];
  w::encode_calibrate_command(100, 5000, cmd);
  cmd[5] = static_cast<std::uint8_t>(cmd[5] ^ 0x01);
  for (auto b : cmd) dev.on_byte(b, now);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandCalibrate);
  EXPECT_EQ(a.status, w::kStatusBadCrc);
  EXPECT_FALSE(dev.calibrating());
}

TEST_F(FwDevice, PayloadBytesAreNotCommands) {
  boot(0);
  // N = 0x5252 ('R' 'R'), interval 0x1388 (5000): the 'R' bytes are payload.
  send_calibrate(0x5252, 5000);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(as_ack(frames[0]).status, w::kStatusOk);
}

// --- malformed input --------------------------------------------------------------

TEST_F(FwDevice, UnknownBytesAreAnsweredWithTheirValue) {
  boot(0);
  for (const std::uint8_t b :
       {std::uint8_t{0x00}, std::uint8_t{0xFF}, std::uint8_t{'r'}, std::uint8_t{w::kHeaderPaper}}) {
    dev.on_byte(b, now);
    const auto a = as_ack(take_one());
    EXPECT_EQ(a.command, b);
    EXPECT_EQ(a.status, w::kStatusUnknownCommand);
    advance(Device::kUnknownAckIntervalUs);  // one answer per interval at most
  }
}

// A flood of unknown bytes at the full line rate (one byte every 87 us at
// 115200 baud) gets at most one AckFrame per kUnknownAckIntervalUs back: the
// device never sends more than it receives (its UART never backs up), and
// its loop keeps integrating and answering.
TEST_F(FwDevice, UnknownByteFloodSendsLessThanItReceives) {
  boot(0);
  bus.z_constant = 131;  // 1 deg/s
  const std::uint32_t t0 = now;
  const std::int32_t yaw0 = dev.integrator().yaw_udeg();
  std::size_t received = 0, sent = 0, acks = 0;
  for (int i = 0; i < 20000; ++i) {  // 1.74 s of line time
    now += 87;
    dev.on_byte(static_cast<std::uint8_t>(0x80 + i % 32), now);  // none is a command
    ++received;
    dev.poll(now);
    for (const auto& f : take()) {
      sent += f.size();
      const auto a = as_ack(f);
      EXPECT_EQ(a.status, w::kStatusUnknownCommand);
      ++acks;
    }
  }
  EXPECT_LT(sent, received / 50) << "acks: " << acks;
  EXPECT_GE(acks, 2u) << "still answered now and then";
  EXPECT_LE(acks, (now - t0) / Device::kUnknownAckIntervalUs + 1);
  EXPECT_NEAR(dev.integrator().yaw_udeg() - yaw0, static_cast<double>(now - t0), 200.0)
      << "integration went on";
  send({w::kRequestExtended});
  EXPECT_EQ(as_extended(take_one()).flags, 0) << "commands still answered at once";
}

TEST_F(FwDevice, CommandCutShortTimesOutAsTruncated) {
  boot(0);
  send({w::kCommandCalibrate, 0x10, 0x00});
  advance(w::kCommandTimeoutMs * 1000u);
  EXPECT_TRUE(take().empty()) << "exactly 50 ms: still waiting";
  advance(1000);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandCalibrate);
  EXPECT_EQ(a.status, w::kStatusTruncated);
  EXPECT_FALSE(dev.calibrating());
  send({w::kRequestPaper});
  EXPECT_NE(as_paper(take_one()), w::kBinary16QuietNaN) << "the parser is back to idle";
}

TEST_F(FwDevice, ByteAfterTheTimeoutStartsANewCommand) {
  boot(0);
  send({w::kCommandCalibrate, 0x10});
  now += w::kCommandTimeoutMs * 1000u + 1;  // no poll in between
  send({w::kRequestPaper});
  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(as_ack(frames[0]).status, w::kStatusTruncated);
  EXPECT_EQ(frames[1][0], w::kHeaderPaper);
}

// --- watchdog --------------------------------------------------------------------

TEST_F(FwDevice, FramesSayTheLastResetWasTheWatchdogs) {
  bus.z_constant = 0;
  dev.begin(now, true);
  advance(kBootDoneUs + 1000);
  EXPECT_EQ(dev.flags(), w::kFlagWatchdogReset) << "calibrated, after a watchdog reset";
  send({w::kCommandIdentify, w::kRequestExtended});
  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(as_identity(frames[0]).flags, w::kFlagWatchdogReset);
  EXPECT_EQ(as_extended(frames[1]).flags, w::kFlagWatchdogReset);
  send_calibrate(10, 5000);
  advance(60000);
  take();
  EXPECT_EQ(dev.flags(), w::kFlagWatchdogReset) << "until the next reset";
}

TEST_F(FwDevice, AnOrdinaryResetHasNoWatchdogFlag) {
  boot(0);
  send({w::kCommandIdentify});
  EXPECT_EQ(as_identity(take_one()).flags & w::kFlagWatchdogReset, 0);
}

// --- sensor faults ----------------------------------------------------------------

TEST_F(FwDevice, MissingSensorIsReportedNotWaitedFor) {
  bus.responding = false;
  dev.begin(now);
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
  advance(kBootDoneUs + 10000);
  send({w::kRequestPaper, w::kRequestExtended, w::kCommandIdentify});
  const auto frames = take();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(as_paper(frames[0]), w::kBinary16QuietNaN);
  EXPECT_EQ(as_extended(frames[1]).flags, w::kFlagSensorFault | w::kFlagUncalibrated);
  EXPECT_EQ(as_identity(frames[2]).who_am_i, 0) << "unreadable";
  // A recalibration is accepted, then reports the fault.
  send_calibrate(10, 5000);
  const auto f2 = take();
  ASSERT_EQ(f2.size(), 2u);
  EXPECT_EQ(as_ack(f2[0]).status, w::kStatusOk);
  const auto cal = as_calibration(f2[1]);
  EXPECT_EQ(cal.status, w::kStatusSensorFault);
  EXPECT_EQ(cal.bias_sum, 0);
  // Plugged in again: the next recalibration re-initialises the sensor.
  bus.responding = true;
  bus.z_constant = 50;
  send_calibrate(10, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  EXPECT_EQ(bus.reg(reg(Register::pwr_mgmt_1)), 0x03);
  advance(50000);
  const auto ok = as_calibration(take_one());
  EXPECT_EQ(ok.status, w::kStatusOk);
  EXPECT_EQ(ok.bias_sum, 500);
  EXPECT_EQ(dev.flags(), 0);
}

// A sensor cut off mid-byte (a reset or a glitch during a read) holds SDA
// low until it has clocked out its byte: every transfer fails until the bus
// is freed. Each sensor initialisation (boot, and `C` after a fault) frees
// it first, so the recalibration succeeds.
TEST_F(FwDevice, SensorHoldingSdaLowIsFreedBeforeTheReinit) {
  boot(0);
  bus.z_constant = 131;
  advance(100000);
  bus.hold_sda_low(5);  // the rest of a byte
  advance(1000);
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault);
  EXPECT_EQ(bus.recoveries, 1u) << "only at boot so far";
  send_calibrate(10, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  EXPECT_EQ(bus.recoveries, 2u);
  EXPECT_EQ(bus.clocks, 5u) << "clocked until SDA was released";
  EXPECT_TRUE(bus.stopped) << "then a STOP";
  EXPECT_EQ(bus.reg(reg(Register::pwr_mgmt_1)), 0x03) << "re-initialised";
  bus.z_constant = 50;
  advance(50000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.status, w::kStatusOk);
  EXPECT_EQ(cal.bias_sum, 500);
  EXPECT_EQ(dev.flags(), 0);
}

TEST_F(FwDevice, BusStuckAfterNineClocksStaysASensorFault) {
  boot(0);
  bus.hold_sda_low(1000);  // never lets go
  advance(1000);
  send_calibrate(10, 5000);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(as_ack(frames[0]).status, w::kStatusOk);
  EXPECT_EQ(as_calibration(frames[1]).status, w::kStatusSensorFault);
  EXPECT_EQ(bus.clocks, 9u) << "gives up after 9 clocks";
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
}

TEST_F(FwDevice, WrongWhoAmIIsASensorFault) {
  RegisterBus other(kMpu6050Address, 0x70);  // an MPU6500's id
  CaptureOut o;
  Device d(other, o);
  d.begin(now);
  EXPECT_EQ(d.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
  d.on_byte(w::kCommandIdentify, now);
  const auto frames = o.frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(as_identity(frames[0]).who_am_i, 0x70);
  EXPECT_EQ(other.reg(reg(Register::pwr_mgmt_1)), 0x40) << "an unknown part is not configured";
}

TEST_F(FwDevice, RegistersThatDoNotReadBackAreASensorFault) {
  bus.ignore_writes = true;
  dev.begin(now);
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
}

TEST_F(FwDevice, SensorLostWhileIntegratingStopsTheYaw) {
  boot(0);
  bus.z_constant = 131;
  advance(1000000);
  bus.responding = false;
  advance(1000);
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault);
  const std::int32_t yaw = dev.integrator().yaw_udeg();
  advance(100000);
  EXPECT_EQ(dev.integrator().yaw_udeg(), yaw);
  send({w::kRequestPaper, w::kRequestExtended});
  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(as_paper(frames[0]), w::kBinary16QuietNaN) << "no trustworthy yaw";
  EXPECT_EQ(as_extended(frames[1]).flags, w::kFlagSensorFault);
}

TEST_F(FwDevice, SensorLostWhileCalibratingEndsTheCalibration) {
  boot(0);
  send_calibrate(100, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(20000);
  bus.responding = false;
  advance(5000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.status, w::kStatusSensorFault);
  EXPECT_FALSE(dev.calibrating());
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault | w::kFlagUncalibrated);
}

// --- rate stream ------------------------------------------------------------------

TEST_F(FwDevice, RateStreamSendsTheRawSampleOfEverySlot) {
  boot(0);
  bus.z_constant = 147;
  send_stream(5000);
  const auto ack = as_ack(take_one());
  EXPECT_EQ(ack.command, w::kCommandStream);
  EXPECT_EQ(ack.status, w::kStatusOk);
  EXPECT_EQ(dev.flags(), w::kFlagStreaming);
  advance(4000);
  EXPECT_TRUE(take().empty()) << "slot 0 is due one interval after the command";
  for (std::uint16_t k = 0; k < 20; ++k) {
    bus.z_constant = static_cast<std::int16_t>(-300 + 37 * k);
    advance(1000);
    const auto r = as_rate(take_one());
    EXPECT_EQ(r.seq, k);
    EXPECT_EQ(r.raw_z, -300 + 37 * k) << "the raw sample, no bias removed";
    advance(4000);
    EXPECT_TRUE(take().empty()) << "one frame per slot";
  }
}

TEST_F(FwDevice, RateStreamSkipsTheSlotsOfALateLoop) {
  boot(0);
  send_stream(2000);
  take();
  advance(2000, 2000);  // slot 0 on time
  advance(7000, 7000);  // slots 1..3 due at 4, 6, 8 ms, polled at 9 ms
  advance(2000, 2000);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(as_rate(frames[0]).seq, 0);
  EXPECT_EQ(as_rate(frames[1]).seq, 3) << "slots 1 and 2 are gone, their numbers with them";
  EXPECT_EQ(as_rate(frames[2]).seq, 4) << "back on the schedule";
}

TEST_F(FwDevice, RateStreamStopsAndRestartsFromSeqZero) {
  boot(0);
  send_stream(1000);
  take();
  advance(10000);
  EXPECT_EQ(take().size(), 10u);
  send_stream(0);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  EXPECT_EQ(dev.flags(), 0);
  advance(10000);
  EXPECT_TRUE(take().empty()) << "stopped";
  send_stream(3000);
  take();
  advance(3000);
  EXPECT_EQ(as_rate(take_one()).seq, 0);
  send_stream(1000);  // a new interval while running: a new stream
  take();
  advance(1000);
  EXPECT_EQ(as_rate(take_one()).seq, 0);
}

TEST_F(FwDevice, RateStreamRunsBesideRequestsIntegrationAndCalibration) {
  boot(100);
  bus.z_constant = 100 + 131;  // 1 deg/s above the bias
  send_stream(5000);
  take();
  advance(1000000);
  const auto frames = take();
  EXPECT_EQ(frames.size(), 200u);
  EXPECT_NEAR(dev.integrator().yaw_udeg(), 1000000, 6000) << "the yaw is still integrated";
  send({w::kRequestExtended});
  const auto x = as_extended(take_one());
  EXPECT_EQ(x.flags, w::kFlagStreaming);
  send_calibrate(10, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(60000);
  std::size_t rate = 0, calibration = 0;
  for (const auto& f : take()) {
    if (f[0] == w::kHeaderRate) ++rate;
    if (f[0] == w::kHeaderCalibration) ++calibration;
  }
  EXPECT_EQ(rate, 12u);
  EXPECT_EQ(calibration, 1u) << "the calibration ends while the stream goes on";
}

TEST_F(FwDevice, RateStreamRefusesBadCommands) {
  boot(0);
  std::uint8_t cmd[w::kStreamCommandSize];
  w::encode_stream_command(5000, cmd);
  cmd[3] ^= 0x01;
  for (auto b : cmd) dev.on_byte(b, now);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusBadCrc);
  send_stream(999);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOutOfRange);
  send_stream(60001);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOutOfRange);
  send({w::kCommandStream, 0x88});
  advance(w::kCommandTimeoutMs * 1000u + 1000);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandStream);
  EXPECT_EQ(a.status, w::kStatusTruncated);
  EXPECT_EQ(dev.flags(), 0) << "no stream started";
  send({w::kCommandStream, 0x52, 0x00, 0x00});  // a payload byte 'R' is no request
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusBadCrc);
}

TEST_F(FwDevice, RateStreamEndsOnASensorFault) {
  boot(0);
  send_stream(1000);
  take();
  advance(3000);
  EXPECT_EQ(take().size(), 3u);
  bus.responding = false;
  advance(1000);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandStream);
  EXPECT_EQ(a.status, w::kStatusSensorFault);
  EXPECT_EQ(dev.flags(), w::kFlagSensorFault);
  advance(5000);
  EXPECT_TRUE(take().empty()) << "the stream ended";
  send_stream(1000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusSensorFault) << "cannot start on a faulted sensor";
}

// --- die temperature ------------------------------------------------------------------

w::TemperatureFrame as_temperature(const Frame& f) {
  w::TemperatureFrame t{};
  EXPECT_EQ(f.size(), w::kTemperatureFrameSize);
  EXPECT_TRUE(w::decode(f.data(), t)) << "not a valid temperature frame";
  return t;
}

// Every calibration reads TEMP_OUT once with its bias; 'T' reports it with
// the temperature now, and which calibration it was.
TEST_F(FwDevice, CalibrationsReadTheDieTemperatureAndTReportsIt) {
  const std::uint8_t temp_h = reg(Register::temp_out_h);
  bus.set_reg16(temp_h, -1700);  // 31.53 deg C
  dev.begin(now);
  send({w::kCommandTemperature});
  auto t = as_temperature(take_one());
  EXPECT_EQ(t.cal_temp_raw, w::kTempNotRead) << "no calibration done yet";
  EXPECT_EQ(t.temp_raw, -1700);
  EXPECT_EQ(t.calibrations, 0);
  EXPECT_EQ(t.flags, w::kFlagCalibrating | w::kFlagUncalibrated);
  advance(kBootDoneUs + 1000);
  EXPECT_TRUE(take().empty()) << "the boot calibration stays silent";
  bus.set_reg16(temp_h, -1360);  // the die warms: 32.53 deg C
  send({w::kCommandTemperature});
  t = as_temperature(take_one());
  EXPECT_EQ(t.cal_temp_raw, -1700) << "as read with the boot bias";
  EXPECT_EQ(t.temp_raw, -1360);
  EXPECT_EQ(t.calibrations, 1);
  EXPECT_EQ(t.flags, 0);

  send_calibrate(10, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(9 * 5000);  // 9 of the 10 samples
  EXPECT_TRUE(dev.calibrating());
  bus.set_reg16(temp_h, 100);  // changes before the last sample: that is the one read
  advance(5000);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u) << "the CalibrationFrame alone: its bytes unchanged";
  EXPECT_EQ(as_calibration(frames[0]).status, w::kStatusOk);
  bus.set_reg16(temp_h, 200);
  send({w::kCommandTemperature});
  t = as_temperature(take_one());
  EXPECT_EQ(t.cal_temp_raw, 100);
  EXPECT_EQ(t.temp_raw, 200);
  EXPECT_EQ(t.calibrations, 2);
}

// The temperature belongs to the bias: when it cannot be read, the
// calibration fails as a whole (status 6), as for a failed Z sample.
TEST_F(FwDevice, CalibrationWhoseTemperatureReadFailsIsASensorFault) {
  boot(0);
  bus.fail_reads_of = reg(Register::temp_out_h);
  send_calibrate(10, 5000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(10 * 5000 + 1000);
  const auto cal = as_calibration(take_one());
  EXPECT_EQ(cal.status, w::kStatusSensorFault);
  EXPECT_EQ(cal.bias_sum, 0);
  EXPECT_EQ(dev.flags() & (w::kFlagSensorFault | w::kFlagUncalibrated),
            w::kFlagSensorFault | w::kFlagUncalibrated);
  send({w::kCommandTemperature});
  const auto t = as_temperature(take_one());
  EXPECT_EQ(t.calibrations, 1) << "only the boot calibration completed";
  EXPECT_EQ(t.temp_raw, w::kTempNotRead);
}

TEST_F(FwDevice, TemperatureOfAFaultedSensorIsNotRead) {
  boot(0);
  bus.responding = false;
  send({w::kCommandTemperature});
  const auto t = as_temperature(take_one());
  EXPECT_EQ(t.temp_raw, w::kTempNotRead);
  EXPECT_EQ(t.flags & w::kFlagSensorFault, w::kFlagSensorFault) << "the failed read is a sensor fault";
  EXPECT_EQ(t.calibrations, 1);
}

// --- IMU stream ------------------------------------------------------------------------

class FwDeviceImu : public FwDevice {
 protected:
  void send_imu(std::uint16_t interval_us) {
    std::uint8_t cmd[w::kImuStreamCommandSize];
    w::encode_imu_stream_command(interval_us, cmd);
    for (auto b : cmd) dev.on_byte(b, now);
  }
  // The 7 output registers (accel, temp, gyro) as the fake sensor holds them.
  void set_outputs(std::int16_t base) {
    for (int i = 0; i < 7; ++i) {
      bus.set_reg16(static_cast<std::uint8_t>(reg(Register::accel_xout_h) + 2 * i),
                    static_cast<std::int16_t>(base * (i + 1) - 1000 * i));
    }
  }
  static w::ImuFrame as_imu(const Frame& f) {
    w::ImuFrame m{};
    EXPECT_EQ(f.size(), w::kImuFrameSize);
    EXPECT_TRUE(w::decode(f.data(), m)) << "not a valid IMU frame";
    return m;
  }
};

TEST_F(FwDeviceImu, EverySlotSendsAllChannelsAsTheRegistersHoldThem) {
  boot(0);
  send_imu(2000);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandImuStream);
  EXPECT_EQ(a.status, w::kStatusOk);
  EXPECT_EQ(dev.flags(), w::kFlagStreaming);
  for (std::int16_t k = 0; k < 20; ++k) {
    set_outputs(static_cast<std::int16_t>(17 * k - 150));
    advance(1000, 1000);
    EXPECT_TRUE(take().empty()) << "slot " << k << " is not due yet";
    advance(1000, 1000);
    const auto m = as_imu(take_one());  // CRC checked
    EXPECT_EQ(m.seq, k);
    const std::int16_t base = static_cast<std::int16_t>(17 * k - 150);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(m.accel[i], base * (i + 1) - 1000 * i) << "accel " << i;
      EXPECT_EQ(m.gyro[i], base * (i + 5) - 1000 * (i + 4)) << "gyro " << i;
    }
    EXPECT_EQ(m.temp_raw, base * 4 - 3000);
  }
  // The Z-only stream keeps its own frame, byte for byte.
  send_stream(1000);
  EXPECT_EQ(as_ack(take_one()).command, w::kCommandStream);
  bus.z_constant = 147;
  advance(1000);
  const Frame r = take_one();
  const Frame want = {0xAA, 0x00, 0x00, 0x93, 0x00, 0x7E, 0x30};  // docs/protocol.md's example
  EXPECT_EQ(r, want) << "'S' replaced the IMU stream";
}

TEST_F(FwDeviceImu, LateSlotsAreSkippedWithTheirSeqAndStopWorks) {
  boot(0);
  send_imu(1000);
  take();
  advance(1000, 1000);
  advance(4000, 4000);  // slots 1..3 late
  const auto f = take();
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(as_imu(f[0]).seq, 0);
  EXPECT_EQ(as_imu(f[1]).seq, 4);
  send_stream(0);  // 'S' 0 stops whichever stream runs
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  advance(5000);
  EXPECT_TRUE(take().empty());
  EXPECT_EQ(dev.flags(), 0);
  send_imu(1000);
  take();
  send_imu(0);
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandImuStream);
  EXPECT_EQ(a.status, w::kStatusOk);
  advance(5000);
  EXPECT_TRUE(take().empty());
}

TEST_F(FwDeviceImu, RefusesBadCommandsAndEndsOnASensorFault) {
  boot(0);
  std::uint8_t cmd[w::kImuStreamCommandSize];
  w::encode_imu_stream_command(1000, cmd);
  cmd[3] ^= 0x80;
  for (auto b : cmd) dev.on_byte(b, now);
  auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandImuStream);
  EXPECT_EQ(a.status, w::kStatusBadCrc);
  send_imu(999);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOutOfRange);
  send({w::kCommandImuStream, 0xE8});
  advance(w::kCommandTimeoutMs * 1000u + 1000);
  a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandImuStream);
  EXPECT_EQ(a.status, w::kStatusTruncated);
  send_imu(1000);
  take();
  advance(2000);
  EXPECT_EQ(take().size(), 2u);
  bus.responding = false;
  advance(1000);
  a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandImuStream);
  EXPECT_EQ(a.status, w::kStatusSensorFault);
  send_imu(1000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusSensorFault);
}

// --- baud ------------------------------------------------------------------------------

class FwDeviceBaud : public FwDevice {
 protected:
  void send_baud(std::uint32_t baud) {
    std::uint8_t cmd[w::kBaudCommandSize];
    w::encode_baud_command(baud, cmd);
    for (auto b : cmd) dev.on_byte(b, now);
  }
};

TEST_F(FwDeviceBaud, SwitchIsAcknowledgedAtTheOldBaudFirst) {
  boot(0);
  EXPECT_EQ(dev.baud(), w::kBaudDefault);
  send_baud(w::kBaudFast);
  ASSERT_EQ(out.baud_switches.size(), 1u);
  EXPECT_EQ(out.baud_switches[0].first, w::kBaudFast);
  EXPECT_EQ(out.baud_switches[0].second, w::kAckFrameSize) << "the Ack was written before the switch";
  const auto a = as_ack(take_one());
  EXPECT_EQ(a.command, w::kCommandBaud);
  EXPECT_EQ(a.status, w::kStatusOk);
  EXPECT_EQ(dev.baud(), w::kBaudFast);
  send_baud(w::kBaudDefault);  // and back, on request
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusOk);
  ASSERT_EQ(out.baud_switches.size(), 2u);
  EXPECT_EQ(out.baud_switches[1].first, w::kBaudDefault);
  EXPECT_EQ(dev.baud(), w::kBaudDefault);
}

TEST_F(FwDeviceBaud, RefusesOtherSpeedsAndBadCrcs) {
  boot(0);
  for (const std::uint32_t b : {250000u, 1000000u, 9600u, 0u}) {
    send_baud(b);
    const auto a = as_ack(take_one());
    EXPECT_EQ(a.command, w::kCommandBaud);
    EXPECT_EQ(a.status, w::kStatusOutOfRange) << b;
  }
  std::uint8_t cmd[w::kBaudCommandSize];
  w::encode_baud_command(w::kBaudFast, cmd);
  cmd[5] ^= 0x01;
  for (auto x : cmd) dev.on_byte(x, now);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusBadCrc);
  send({w::kCommandBaud, 0x20, 0xA1});
  advance(w::kCommandTimeoutMs * 1000u + 1000);
  EXPECT_EQ(as_ack(take_one()).status, w::kStatusTruncated);
  EXPECT_TRUE(out.baud_switches.empty());
  EXPECT_EQ(dev.baud(), w::kBaudDefault);
}

// At the fast baud, valid commands keep the link; silence (or only
// unknown bytes and bad CRCs) for kBaudFallbackMs returns it to 115200 and
// stops the stream.
TEST_F(FwDeviceBaud, FallsBackWhenNoValidCommandArrives) {
  boot(0);
  send_baud(w::kBaudFast);
  take();
  std::uint8_t cmd[w::kImuStreamCommandSize];
  w::encode_imu_stream_command(1000, cmd);
  for (auto b : cmd) dev.on_byte(b, now);
  take();
  const std::uint32_t fallback_us = static_cast<std::uint32_t>(w::kBaudFallbackMs) * 1000u;
  for (int i = 0; i < 5; ++i) {  // a 'T' every second: 5 s at the fast baud
    advance(1000000);
    send({w::kCommandTemperature});
  }
  take();
  EXPECT_EQ(dev.baud(), w::kBaudFast);
  EXPECT_EQ(out.baud_switches.size(), 1u);
  // Now only noise: an unknown byte and a 'Z' with a wrong CRC.
  const std::uint32_t last_valid = now;
  advance(1000000);
  send({0x00});
  send({w::kCommandZero, 0x00});
  advance(fallback_us - 1000000 - 2000);
  EXPECT_EQ(dev.baud(), w::kBaudFast) << "not yet";
  while (dev.baud() == w::kBaudFast && now - last_valid < fallback_us + 5000) advance(1000);
  EXPECT_EQ(dev.baud(), w::kBaudDefault);
  EXPECT_GE(now - last_valid, fallback_us);
  EXPECT_LE(now - last_valid, fallback_us + 1000);
  ASSERT_EQ(out.baud_switches.size(), 2u);
  EXPECT_EQ(out.baud_switches[1].first, w::kBaudDefault);
  EXPECT_EQ(dev.flags() & w::kFlagStreaming, 0) << "the stream stopped";
  take();
  advance(5000);
  EXPECT_TRUE(take().empty());
  // At 115200 there is no fallback: silence changes nothing.
  advance(2 * fallback_us, 10000);
  EXPECT_EQ(out.baud_switches.size(), 2u);
  send({w::kRequestPaper});
  EXPECT_EQ(take_one().size(), w::kPaperFrameSize) << "answers at 115200";
}

// --- time -----------------------------------------------------------------------------

class FwDeviceNearWrap : public FwDevice {
 protected:
  FwDeviceNearWrap() : FwDevice(0xFFFFFFFFu - 120000u) {}  // the wrap falls in the boot calibration
};

TEST_F(FwDeviceNearWrap, CalibrationAndIntegrationSurviveTheMicrosWrap) {
  bus.z_queue = {140, 150, 145, 151, 146, 139, 155, 147, 148, 149};
  bus.z_constant = 147 + 131;
  dev.begin(now);
  advance(kBootDoneUs);
  ASSERT_FALSE(dev.calibrating());
  EXPECT_EQ(dev.bias().sum(), 1470);
  EXPECT_LT(now, 1000000u) << "the wrap happened";
  advance(2000000);
  const std::uint32_t integrated_us = now - (start + kBootLastSampleUs);  // wraps correctly
  EXPECT_EQ(integrated_us, 2005000u);
  EXPECT_NEAR(dev.integrator().yaw_udeg(), integrated_us, 1) << "1 deg/s";
}

}  // namespace
}  // namespace gyro::fw
