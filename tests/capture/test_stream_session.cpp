// test_stream_session.cpp: the rate stream recording state machine
// (apps/gyro-capture/src/stream_session.h) with a fake clock and a fake host:
// identify, start, record with lost and stale frames, stop, and every way
// it fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gyro/wire.h"
#include "stream_session.h"

namespace gyro::capture {
namespace {

namespace w = gyro::wire;
using std::chrono::milliseconds;

using Bytes = std::vector<std::uint8_t>;

class FakeStreamHost : public StreamHost {
 public:
  void send(std::span<const std::uint8_t> bytes) override { sent.emplace_back(bytes.begin(), bytes.end()); }
  Result<void> set_baud(std::uint32_t baud) override {
    if (fail_set_baud) return make_error(Errc::io_error, "tcsetattr: Invalid argument");
    bauds.push_back(baud);
    return {};
  }
  Result<void> begin(const StreamStart& s) override {
    ++begins;
    start = s;
    return {};
  }
  Result<void> write(const RateSample& s) override {
    if (fail_write_at && samples.size() == *fail_write_at)
      return make_error(Errc::io_error, "runs/still.csv.partial: write failed: No space left on device");
    samples.push_back(s);
    return {};
  }
  Result<void> write(const ImuSample& s) override {
    if (fail_write_at && imu_samples.size() == *fail_write_at)
      return make_error(Errc::io_error, "runs/imu.csv.partial: write failed: No space left on device");
    imu_samples.push_back(s);
    return {};
  }
  Result<void> end(bool c, std::string_view) override {
    ++ends;
    completed = c;
    return {};
  }
  void note(std::string_view text) override { notes.emplace_back(text); }

  std::vector<Bytes> sent;
  std::vector<RateSample> samples;
  std::vector<ImuSample> imu_samples;
  std::vector<std::string> notes;
  StreamStart start{};
  int begins = 0, ends = 0;
  bool completed = false;
  std::optional<std::size_t> fail_write_at;
  std::vector<std::uint32_t> bauds;  // the port's switches, in order
  bool fail_set_baud = false;
};

template <typename Frame>
Bytes bytes_of(const Frame& f, std::size_t size) {
  Bytes b(size);
  w::encode(f, b.data());
  return b;
}
Bytes identity(std::uint8_t flags = 0, std::uint8_t fs_sel = 0) {
  return bytes_of(w::IdentityFrame{0, 1, 0, 10, 5000, fs_sel, 2, 0x68, flags}, w::kIdentityFrameSize);
}
Bytes ack(std::uint8_t status) { return bytes_of(w::AckFrame{w::kCommandStream, status}, w::kAckFrameSize); }
Bytes rate(std::uint16_t seq, std::int16_t raw) {
  return bytes_of(w::RateFrame{seq, raw}, w::kRateFrameSize);
}
Bytes stream_command(std::uint16_t interval_us) {
  Bytes b(w::kStreamCommandSize);
  w::encode_stream_command(interval_us, b.data());
  return b;
}
Bytes imu_ack(std::uint8_t status) {
  return bytes_of(w::AckFrame{w::kCommandImuStream, status}, w::kAckFrameSize);
}
Bytes imu(std::uint16_t seq, std::int16_t gz) {
  return bytes_of(w::ImuFrame{seq, {-120, 65, 16390}, -1700, {594, 6, gz}}, w::kImuFrameSize);
}
Bytes baud_ack(std::uint8_t status) {
  return bytes_of(w::AckFrame{w::kCommandBaud, status}, w::kAckFrameSize);
}
Bytes temperature() { return bytes_of(w::TemperatureFrame{-1700, -1360, 1, 0}, w::kTemperatureFrameSize); }
Bytes baud_command(std::uint32_t baud) {
  Bytes b(w::kBaudCommandSize);
  w::encode_baud_command(baud, b.data());
  return b;
}
const Bytes kTemperatureRequest{w::kCommandTemperature};
std::size_t count(const std::vector<Bytes>& sent, const Bytes& b) {
  return static_cast<std::size_t>(std::count(sent.begin(), sent.end(), b));
}
Bytes imu_stream_command(std::uint16_t interval_us) {
  Bytes b(w::kImuStreamCommandSize);
  w::encode_imu_stream_command(interval_us, b.data());
  return b;
}

class StreamSessionTest : public ::testing::Test {
 protected:
  StreamSessionTest() { config.seconds = 1.0; }  // 200 slots at 5 ms

  void feed(const Bytes& b) { session->on_bytes(b, now); }
  void tick(Duration d) {
    now += d;
    session->on_timer(now);
  }
  // Runs identify and the start to the point where frames are recorded.
  void start_streaming() {
    session.emplace(config, host);
    session->start(now);
    ASSERT_EQ(host.sent.size(), 1u);
    EXPECT_EQ(host.sent[0], Bytes{w::kCommandIdentify});
    feed(identity());
    ASSERT_EQ(host.sent.size(), 2u);
    EXPECT_EQ(host.sent[1], stream_command(config.interval_us));
    feed(ack(w::kStatusOk));
    ASSERT_EQ(session->phase(), StreamPhase::streaming);
  }

  StreamConfig config;
  FakeStreamHost host;
  std::optional<StreamSession> session;
  Time now{std::chrono::seconds(100)};
};

TEST_F(StreamSessionTest, RecordsEverySlotThenStopsTheStream) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(rate(77, 5));  // an older stream's frame before the ack: not recorded
  feed(ack(w::kStatusOk));
  for (std::uint16_t k = 0; k < 200; ++k) {
    now += milliseconds(5);
    feed(rate(k, static_cast<std::int16_t>(147 + (k % 3))));
  }
  EXPECT_EQ(host.start.lsb_per_dps, 131.0);
  EXPECT_EQ(host.start.interval_us, 5000);
  ASSERT_EQ(host.samples.size(), 200u);
  EXPECT_EQ(host.samples.front().raw_lsb, 147);
  EXPECT_DOUBLE_EQ(host.samples.back().t_s, 0.995);
  EXPECT_EQ(session->phase(), StreamPhase::stopping);
  EXPECT_EQ(host.sent.back(), stream_command(0)) << "the stream is stopped after the last slot";
  feed(rate(200, 1));  // in flight: not recorded
  feed(ack(w::kStatusOk));
  EXPECT_EQ(session->outcome(), StreamOutcome::completed);
  EXPECT_EQ(host.samples.size(), 200u);
  EXPECT_EQ(host.ends, 1);
  EXPECT_TRUE(host.completed);
  EXPECT_FALSE(session->next_deadline());
}

TEST_F(StreamSessionTest, LostAndStaleFramesAreCountedAndLostSlotsWritten) {
  start_streaming();
  for (std::uint16_t k = 0; k < 10; ++k) feed(rate(k, 1));
  feed(rate(13, 1));  // 10..12 lost
  feed(rate(12, 1));  // late: stale
  const StreamStats st = session->stats();
  EXPECT_EQ(st.slots, 14u);
  EXPECT_EQ(st.lost, 3u);
  EXPECT_EQ(st.stale, 1u);
  ASSERT_EQ(host.samples.size(), 14u);
  EXPECT_TRUE(host.samples[11].lost);
  EXPECT_TRUE(std::isnan(host.samples[11].rate_dps));
}

TEST_F(StreamSessionTest, AFrameBeyondTheEndWritesOnlyUpToTheEnd) {
  start_streaming();
  feed(rate(0, 1));
  feed(rate(250, 1));  // 1..249 lost, but the recording has 200 slots
  EXPECT_EQ(host.samples.size(), 200u);
  EXPECT_EQ(host.samples.back().seq, 199u);
  EXPECT_EQ(session->phase(), StreamPhase::stopping);
}

TEST_F(StreamSessionTest, IdentifyIsRetriedThenFailsWithAMessage) {
  session.emplace(config, host);
  session->start(now);
  for (int i = 1; i < config.identify_attempts; ++i) tick(config.command_timeout);
  EXPECT_EQ(host.sent.size(), static_cast<std::size_t>(config.identify_attempts));
  tick(config.command_timeout);
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("no answer to identify after 8 tries"), std::string::npos)
      << session->message();
  EXPECT_EQ(host.begins, 0) << "no file for a device that never answered";
}

TEST_F(StreamSessionTest, ASensorFaultAtIdentifyIsRefused) {
  session.emplace(config, host);
  session->start(now);
  feed(identity(w::kFlagSensorFault));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("sensor fault"), std::string::npos);
  EXPECT_EQ(host.begins, 0);
}

TEST_F(StreamSessionTest, TheFullScaleSetsTheSensitivity) {
  session.emplace(config, host);
  session->start(now);
  feed(identity(0, 3));
  EXPECT_DOUBLE_EQ(host.start.lsb_per_dps, 16.4);
}

TEST_F(StreamSessionTest, ARefusedStartNamesTheStatus) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(ack(w::kStatusUnknownCommand));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("unknown command"), std::string::npos) << session->message();
  EXPECT_EQ(host.ends, 1);
  EXPECT_FALSE(host.completed) << "the empty file stays partial";
}

TEST_F(StreamSessionTest, AnUnansweredStartFails) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  tick(config.command_timeout);
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("did not answer the rate stream command"), std::string::npos);
}

TEST_F(StreamSessionTest, SilenceFailsTheRecordingAndKeepsItPartial) {
  start_streaming();
  for (std::uint16_t k = 0; k < 50; ++k) feed(rate(k, 1));
  tick(config.silence_limit - milliseconds(1));
  EXPECT_EQ(session->phase(), StreamPhase::streaming);
  tick(milliseconds(1));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("stopped streaming"), std::string::npos) << session->message();
  EXPECT_NE(session->message().find("after 50 slots"), std::string::npos) << session->message();
  EXPECT_EQ(host.sent.back(), stream_command(0)) << "the device is asked to stop";
  EXPECT_FALSE(host.completed);
  EXPECT_EQ(host.samples.size(), 50u) << "everything received is kept";
}

TEST_F(StreamSessionTest, ASensorFaultMidStreamFails) {
  start_streaming();
  feed(rate(0, 1));
  feed(ack(w::kStatusSensorFault));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("sensor fault"), std::string::npos);
  EXPECT_NE(session->message().find("after 1 slots"), std::string::npos) << session->message();
}

TEST_F(StreamSessionTest, StopKeepsThePartialAndStopsTheDevice) {
  start_streaming();
  for (std::uint16_t k = 0; k < 20; ++k) feed(rate(k, 1));
  session->stop("SIGTERM", now);
  EXPECT_EQ(session->outcome(), StreamOutcome::stopped);
  EXPECT_EQ(host.sent.back(), stream_command(0));
  EXPECT_FALSE(host.completed);
  EXPECT_NE(session->message().find("SIGTERM"), std::string::npos);
  feed(rate(20, 1));
  EXPECT_EQ(host.samples.size(), 20u) << "nothing after the stop";
}

TEST_F(StreamSessionTest, AWriteFailureFailsWithTheFilesMessage) {
  host.fail_write_at = 5;
  start_streaming();
  for (std::uint16_t k = 0; k < 10; ++k) feed(rate(k, 1));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("No space left"), std::string::npos);
  EXPECT_EQ(host.samples.size(), 5u);
}

TEST_F(StreamSessionTest, OtherChannelsThanGzAloneRecordTheImuStream) {
  config.channels = *ImuChannels::parse("gx,gy,gz,ax,ay,az,temp");
  config.interval_us = 1000;  // 1000 slots in the second
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  EXPECT_EQ(host.start.channels, ImuChannels::all()) << "the host opens an IMU file";
  ASSERT_EQ(host.sent.size(), 2u);
  EXPECT_EQ(host.sent[1], imu_stream_command(1000)) << "M, not S";
  feed(ack(w::kStatusOk));  // an Ack for S does not start an M stream
  EXPECT_EQ(session->phase(), StreamPhase::starting);
  feed(imu(9, 1));  // an older stream's frame before the ack
  feed(imu_ack(w::kStatusOk));
  ASSERT_EQ(session->phase(), StreamPhase::streaming);
  for (std::uint16_t k = 0; k < 1000; ++k) {
    if (k == 500) feed(rate(k, 1));      // a RateFrame is no slot of an IMU stream
    if (k == 700 || k == 701) continue;  // lost
    feed(imu(k, static_cast<std::int16_t>(k)));
  }
  ASSERT_EQ(host.imu_samples.size(), 1000u);
  EXPECT_TRUE(host.samples.empty());
  EXPECT_EQ(host.imu_samples[0].raw[static_cast<std::size_t>(ImuChannel::ay)], 65);
  EXPECT_EQ(host.imu_samples[999].raw[static_cast<std::size_t>(ImuChannel::gz)], 999);
  EXPECT_TRUE(host.imu_samples[700].lost);
  EXPECT_EQ(session->stats().lost, 2u);
  EXPECT_EQ(session->stats().received, 998u);
  EXPECT_EQ(host.sent.back(), imu_stream_command(0)) << "the IMU stream is stopped";
  feed(ack(w::kStatusOk));
  EXPECT_EQ(session->phase(), StreamPhase::stopping) << "only the Ack for M ends it";
  feed(imu_ack(w::kStatusOk));
  EXPECT_EQ(session->outcome(), StreamOutcome::completed);
  EXPECT_TRUE(host.completed);
}

TEST_F(StreamSessionTest, OneOtherChannelIsAnImuStreamTooAndItsFaultFails) {
  config.channels = *ImuChannels::parse("temp");
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  EXPECT_EQ(host.sent.back(), imu_stream_command(config.interval_us));
  feed(imu_ack(w::kStatusOk));
  feed(imu(0, 1));
  feed(ack(w::kStatusSensorFault));  // S's: not this stream
  EXPECT_EQ(session->phase(), StreamPhase::streaming);
  feed(imu_ack(w::kStatusSensorFault));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("sensor fault"), std::string::npos) << session->message();
}

TEST_F(StreamSessionTest, ARefusedImuStreamNamesIt) {
  config.channels = ImuChannels::all();
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(imu_ack(w::kStatusUnknownCommand));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("refused the IMU stream"), std::string::npos) << session->message();
}

// --- the fast baud ---------------------------------------------------------

class FastStreamTest : public StreamSessionTest {
 protected:
  FastStreamTest() {
    config.channels = ImuChannels::all();
    config.interval_us = 1000;
    config.seconds = 3.0;
    config.stream_baud = w::kBaudFast;
  }
  // Identify, switch, confirm, start: streaming at 500000.
  void start_fast() {
    session.emplace(config, host);
    session->start(now);
    feed(identity());
    ASSERT_EQ(host.sent.back(), baud_command(w::kBaudFast)) << "B 500000 right after identify";
    EXPECT_TRUE(host.bauds.empty()) << "the port waits for the Ack";
    feed(baud_ack(w::kStatusOk));
    ASSERT_EQ(host.bauds, std::vector<std::uint32_t>{w::kBaudFast});
    EXPECT_EQ(host.sent.back(), kTemperatureRequest) << "the new speed is proven with a T";
    EXPECT_EQ(host.begins, 0) << "no file before the link is proven";
    feed(temperature());
    EXPECT_EQ(host.start.switched_baud, w::kBaudFast);
    EXPECT_EQ(host.sent.back(), imu_stream_command(1000));
    feed(imu_ack(w::kStatusOk));
    ASSERT_EQ(session->phase(), StreamPhase::streaming);
  }
};

TEST_F(FastStreamTest, SwitchesAfterIdentifyKeepsTheLinkAliveAndSwitchesBackAtTheEnd) {
  start_fast();
  const std::size_t sent_before = host.sent.size();
  for (std::uint16_t k = 0; k < 3000; ++k) {
    now += milliseconds(1);
    session->on_timer(now);
    feed(imu(k, 1));
    if (k == 1500) feed(temperature());  // a keep-alive's answer: not a slot
  }
  ASSERT_EQ(host.imu_samples.size(), 3000u);
  EXPECT_EQ(session->stats().lost, 0u);
  const std::vector<Bytes> during(host.sent.begin() + static_cast<std::ptrdiff_t>(sent_before),
                                  host.sent.end());
  // A T at 1, 2 and 3 s of the PC's clock (the last one just before the
  // 3000th slot), never two for the same second.
  EXPECT_EQ(count(during, kTemperatureRequest), 3u);
  EXPECT_EQ(session->stats().keepalives, 3u);
  EXPECT_EQ(host.sent.back(), imu_stream_command(0));
  feed(imu_ack(w::kStatusOk));
  EXPECT_EQ(session->phase(), StreamPhase::restoring);
  EXPECT_EQ(host.sent.back(), baud_command(w::kBaudDefault));
  EXPECT_EQ(host.bauds.size(), 1u) << "the port stays fast until the device acks";
  feed(baud_ack(w::kStatusOk));
  EXPECT_EQ(host.bauds, (std::vector<std::uint32_t>{w::kBaudFast, w::kBaudDefault}));
  EXPECT_EQ(session->outcome(), StreamOutcome::completed);
  EXPECT_TRUE(host.completed);
}

TEST_F(FastStreamTest, TheKeepAliveFollowsTheDevicesClockWhenItRunsAheadOfThePcs) {
  // A rig running faster than the wall clock: 1 s of slots in no PC time.
  start_fast();
  for (std::uint16_t k = 0; k < 1000; ++k) feed(imu(k, 1));
  EXPECT_EQ(host.sent.back(), kTemperatureRequest);
  EXPECT_EQ(session->stats().keepalives, 1u);
}

TEST_F(FastStreamTest, TheKeepAliveFollowsThePcsClockWhenTheDeviceIsSlow) {
  config.silence_limit = std::chrono::seconds(2);
  start_fast();
  feed(imu(0, 1));
  ASSERT_TRUE(session->next_deadline());
  EXPECT_EQ(*session->next_deadline(), now + config.keepalive)
      << "the keep-alive comes before the silence limit";
  tick(config.keepalive);
  EXPECT_EQ(host.sent.back(), kTemperatureRequest);
  EXPECT_EQ(session->phase(), StreamPhase::streaming);
}

TEST_F(FastStreamTest, NoAckForTheSwitchFailsWithThePortLeftAt115200) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  tick(config.command_timeout);
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("no acknowledgement of the switch to 500000 baud"), std::string::npos)
      << session->message();
  EXPECT_NE(session->message().find("--stream-baud"), std::string::npos) << session->message();
  EXPECT_TRUE(host.bauds.empty());
  EXPECT_EQ(host.begins, 0);
}

TEST_F(FastStreamTest, ARefusedSwitchFailsNamingWhy) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusOutOfRange));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("refused the switch to 500000 baud"), std::string::npos)
      << session->message();
  EXPECT_TRUE(host.bauds.empty());
}

TEST_F(FastStreamTest, AFirmwareWithoutTheBaudCommandIsNamed) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusUnknownCommand));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("a firmware without B"), std::string::npos) << session->message();
  EXPECT_NE(session->message().find("stays at 115200 baud"), std::string::npos) << session->message();
}

TEST_F(FastStreamTest, NoAnswerAtTheNewSpeedIsRetriedThenThePortGoesBackTo115200) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusOk));
  feed(rate(3, 1));  // garbage that decodes: not the answer wanted
  for (int i = 1; i < config.confirm_attempts; ++i) tick(config.command_timeout);
  EXPECT_EQ(count(host.sent, kTemperatureRequest), static_cast<std::size_t>(config.confirm_attempts));
  EXPECT_EQ(session->phase(), StreamPhase::confirming);
  tick(config.command_timeout);
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("did not answer at that speed"), std::string::npos) << session->message();
  EXPECT_NE(session->message().find("back at 115200 baud"), std::string::npos) << session->message();
  EXPECT_EQ(host.bauds, (std::vector<std::uint32_t>{w::kBaudFast, w::kBaudDefault}));
  EXPECT_EQ(host.begins, 0);
}

TEST_F(FastStreamTest, APortThatCannotSwitchFailsAndIsPutBack) {
  host.fail_set_baud = true;
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusOk));
  EXPECT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_NE(session->message().find("cannot switch the port to 500000 baud"), std::string::npos)
      << session->message();
}

TEST_F(FastStreamTest, AStopAtTheFastBaudAsksTheDeviceBackTo115200) {
  start_fast();
  for (std::uint16_t k = 0; k < 10; ++k) feed(imu(k, 1));
  session->stop("SIGTERM", now);
  EXPECT_EQ(session->outcome(), StreamOutcome::stopped);
  ASSERT_GE(host.sent.size(), 2u);
  EXPECT_EQ(host.sent[host.sent.size() - 2], imu_stream_command(0));
  EXPECT_EQ(host.sent.back(), baud_command(w::kBaudDefault));
}

TEST_F(FastStreamTest, AStopWhileTheNewSpeedIsBeingProvenAsksTheDeviceBackToo) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusOk));
  ASSERT_EQ(session->phase(), StreamPhase::confirming);
  session->stop("SIGINT", now);
  EXPECT_EQ(session->outcome(), StreamOutcome::stopped);
  EXPECT_EQ(host.sent.back(), baud_command(w::kBaudDefault));
}

TEST_F(FastStreamTest, AFailureAfterThePortWentBackSendsNoMoreBaudCommands) {
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  feed(baud_ack(w::kStatusOk));
  for (int i = 0; i < config.confirm_attempts; ++i) tick(config.command_timeout);
  ASSERT_EQ(session->outcome(), StreamOutcome::failed);
  EXPECT_EQ(host.sent.back(), kTemperatureRequest) << "nothing after the last try";
  EXPECT_EQ(count(host.sent, baud_command(w::kBaudDefault)), 0u);
}

TEST_F(FastStreamTest, WithoutStreamBaudNothingIsSwitched) {
  config.stream_baud = 0;
  session.emplace(config, host);
  session->start(now);
  feed(identity());
  EXPECT_EQ(host.sent.back(), imu_stream_command(1000));
  feed(imu_ack(w::kStatusOk));
  for (std::uint16_t k = 0; k < 3000; ++k) feed(imu(k, 1));
  feed(imu_ack(w::kStatusOk));
  EXPECT_EQ(session->outcome(), StreamOutcome::completed);
  EXPECT_EQ(count(host.sent, kTemperatureRequest), 0u);
  EXPECT_TRUE(host.bauds.empty());
}

TEST(StreamConfig, ValidateNamesTheOption) {
  StreamConfig c;
  c.interval_us = 999;
  auto r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--stream-interval-us"), std::string::npos);
  c = StreamConfig{};
  c.seconds = 0;
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--seconds"), std::string::npos);
  c = StreamConfig{};
  c.channels = ImuChannels();
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--channels"), std::string::npos);
  EXPECT_TRUE(validate(StreamConfig{}));
  EXPECT_FALSE(StreamConfig{}.imu()) << "gz alone by default: the rate stream";
  c = StreamConfig{};
  c.stream_baud = 250000;
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--stream-baud"), std::string::npos);
  c.stream_baud = w::kBaudFast;
  EXPECT_TRUE(validate(c));
}

}  // namespace
}  // namespace gyro::capture
