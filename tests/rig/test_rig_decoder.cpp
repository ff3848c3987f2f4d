// Process-level test of gyro-rig with libgyro's own decoder (gyro/frame_decoder.h):
// start the rig, open its link as a serial port (termios, raw), send the
// protocol's commands and decode every reply with FrameDecoder. The rig's
// path and the firmware come from compile definitions (tests/rig/CMakeLists.txt).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "gyro/frame_decoder.h"
#include "gyro/wire.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
namespace wire = gyro::wire;

// A gyro-rig child with its stdout on a pipe.
class RigProcess {
 public:
  explicit RigProcess(const std::string& link) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    std::vector<std::string> args = {GYRO_RIG_EXE, "--firmware", GYRO_RIG_FIRMWARE, "--speed", "0",
                                     "--seed",     "3",          "--link",          link};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, GYRO_RIG_EXE, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~RigProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
  }
  // Reads stdout until a line starting with `prefix` (or timeout); returns it.
  std::string wait_line(const std::string& prefix, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      std::size_t nl;
      while ((nl = text_.find('\n')) != std::string::npos) {
        std::string line = text_.substr(0, nl);
        text_.erase(0, nl + 1);
        if (line.rfind(prefix, 0) == 0) return line;
      }
      if (Clock::now() > end) return {};
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0) {
        char buf[512];
        const ssize_t n = ::read(out_, buf, sizeof buf);
        if (n <= 0) return {};
        text_.append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  // SIGTERM and wait; returns the exit status.
  int stop() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  [[nodiscard]] bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string text_;
};

// A raw serial port on the rig's link, and libgyro's decoder behind it.
class Client {
 public:
  explicit Client(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY);
    if (fd_ < 0) return;
    termios t{};
    ::tcgetattr(fd_, &t);
    ::cfmakeraw(&t);
    ::cfsetspeed(&t, B115200);
    ::tcsetattr(fd_, TCSANOW, &t);
  }
  ~Client() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] bool ok() const { return fd_ >= 0; }
  void send(const std::uint8_t* p, std::size_t n) {
    ASSERT_EQ(::write(fd_, p, n), static_cast<ssize_t>(n));
    sent += n;
  }
  void send(std::uint8_t b) { send(&b, 1); }
  // Reads until `count` frames are decoded or `timeout_s`; a 30 ms quiet gap
  // ends a burst (the decoder's end_of_burst()).
  std::vector<gyro::DecodedFrame> frames(std::size_t count, double timeout_s = 10.0) {
    std::vector<gyro::DecodedFrame> out;
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (out.size() < count && Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 30) > 0) {
        std::uint8_t buf[256];
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n <= 0) break;
        received += static_cast<std::size_t>(n);
        dec.feed(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)), out);
      } else {
        dec.end_of_burst(out);
      }
    }
    return out;
  }
  gyro::FrameDecoder dec;
  std::size_t sent = 0, received = 0;

 private:
  int fd_ = -1;
};

std::uint64_t stat_value(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=");
  if (at == std::string::npos) return ~0ull;
  return std::strtoull(line.c_str() + at + key.size() + 2, nullptr, 10);
}

// A rig on a link in a fresh temporary directory (removed at the end).
struct RigSession {
  explicit RigSession(const std::string& name)
      : dir(std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()))),
        link((std::filesystem::create_directories(dir), (dir / "tty").string())),
        rig(link) {}
  ~RigSession() { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  std::string link;
  RigProcess rig;
};

}  // namespace

TEST(RigDecoder, EveryCommandDecodesWithLibgyro) {
  // Setup
  RigSession session("gyro-rig-dec-");
  RigProcess& rig = session.rig;
  ASSERT_TRUE(rig.started());
  ASSERT_FALSE(rig.wait_line("gyro-rig: ready", 20).empty());
  Client c(session.link);
  ASSERT_TRUE(c.ok());

  // Act / check: identify.
  c.send(wire::kCommandIdentify);
  auto f = c.frames(1);
  ASSERT_EQ(f.size(), 1u);
  ASSERT_EQ(f[0].kind(), gyro::FrameKind::identity);
  const auto& id = std::get<wire::IdentityFrame>(f[0].frame);
  EXPECT_EQ(id.who_am_i, 0x68);
  EXPECT_EQ(id.flags & wire::kFlagSensorFault, 0);

  // Wait for the boot calibration (N = 10) to end: a recalibrate before
  // that is refused as busy.
  bool calibrating = true;
  for (int i = 0; i < 500 && calibrating; ++i) {
    c.send(wire::kRequestExtended);
    auto x = c.frames(1);
    ASSERT_EQ(x.size(), 1u);
    ASSERT_EQ(x[0].kind(), gyro::FrameKind::extended);
    calibrating = (std::get<wire::ExtendedFrame>(x[0].frame).flags & wire::kFlagCalibrating) != 0;
  }
  ASSERT_FALSE(calibrating);

  // Recalibrate with N = 200: an ack now, the calibration frame 1 s later.
  std::uint8_t cmd[wire::kCalibrateCommandSize];
  wire::encode_calibrate_command(200, 5000, cmd);
  c.send(cmd, sizeof cmd);
  f = c.frames(2, 20.0);
  ASSERT_EQ(f.size(), 2u);
  ASSERT_EQ(f[0].kind(), gyro::FrameKind::ack);
  EXPECT_EQ(std::get<wire::AckFrame>(f[0].frame).status, wire::kStatusOk);
  ASSERT_EQ(f[1].kind(), gyro::FrameKind::calibration);
  const auto& cal = std::get<wire::CalibrationFrame>(f[1].frame);
  EXPECT_EQ(cal.samples, 200);
  // The model's default Z bias is 1.122 deg/s; 200 samples of 0.070 deg/s
  // white noise and 0.004 deg/s of instability: 5 sigma is 0.03 deg/s.
  EXPECT_NEAR(cal.bias_sum / 200.0 / 131.0, 1.122, 0.03);

  // Extended and paper requests, interleaved, in one burst.
  for (int i = 0; i < 10; ++i) {
    c.send(wire::kRequestExtended);
    c.send(wire::kRequestPaper);
  }
  f = c.frames(20);
  ASSERT_EQ(f.size(), 20u);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i % 2 == 0) {
      ASSERT_EQ(f[i].kind(), gyro::FrameKind::extended) << i;
      EXPECT_LT(std::fabs(gyro::yaw_deg(std::get<wire::ExtendedFrame>(f[i].frame))), 1.0);
    } else {
      ASSERT_EQ(f[i].kind(), gyro::FrameKind::paper) << i;
      EXPECT_TRUE(std::isfinite(gyro::yaw_deg(std::get<wire::PaperFrame>(f[i].frame))));
    }
  }
  EXPECT_EQ(c.dec.stats().bytes_skipped, 0u);

  // Zero (with its CRC-8): acknowledged.
  std::uint8_t zero[wire::kZeroCommandSize];
  wire::encode_zero_command(zero);
  c.send(zero, sizeof zero);
  f = c.frames(1);
  ASSERT_EQ(f.size(), 1u);
  ASSERT_EQ(f[0].kind(), gyro::FrameKind::ack);
  EXPECT_EQ(std::get<wire::AckFrame>(f[0].frame).status, wire::kStatusOk);

  // The rig lost nothing and counted what we counted.
  const std::size_t sent = c.sent, received = c.received;
  const int status = rig.stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string stats = rig.wait_line("gyro-rig: stats", 10);
  ASSERT_FALSE(stats.empty());
  EXPECT_EQ(stat_value(stats, "dropped"), 0u) << stats;
  EXPECT_EQ(stat_value(stats, "pc_to_dev"), sent) << stats;
  EXPECT_EQ(stat_value(stats, "dev_to_pc"), received) << stats;
}

TEST(RigDecoder, RateStreamCarriesTheSensorsRawRate) {
  // Setup
  RigSession session("gyro-rig-rate-");
  ASSERT_TRUE(session.rig.started());
  ASSERT_FALSE(session.rig.wait_line("gyro-rig: ready", 20).empty());
  Client c(session.link);
  ASSERT_TRUE(c.ok());

  // Act: a stream every 5 ms, with paper requests in the middle of it.
  std::uint8_t cmd[wire::kStreamCommandSize];
  wire::encode_stream_command(5000, cmd);
  c.send(cmd, sizeof cmd);
  std::vector<gyro::DecodedFrame> all;
  std::vector<wire::RateFrame> rates;
  std::size_t papers = 0, requested = 0;
  while (rates.size() < 600) {
    if (rates.size() / 100 > requested) {
      c.send(wire::kRequestPaper);
      ++requested;
    }
    auto got = c.frames(1, 5.0);
    ASSERT_FALSE(got.empty()) << "the stream stalled after " << rates.size() << " frames";
    for (const auto& g : got) {
      all.push_back(g);
      if (g.kind() == gyro::FrameKind::rate) rates.push_back(std::get<wire::RateFrame>(g.frame));
      if (g.kind() == gyro::FrameKind::paper) ++papers;
    }
  }
  ASSERT_EQ(all[0].kind(), gyro::FrameKind::ack) << "the answer comes before the first sample";
  EXPECT_EQ(std::get<wire::AckFrame>(all[0].frame).command, wire::kCommandStream);
  EXPECT_EQ(std::get<wire::AckFrame>(all[0].frame).status, wire::kStatusOk);
  wire::encode_stream_command(0, cmd);
  c.send(cmd, sizeof cmd);
  bool stopped = false;
  for (int i = 0; i < 50 && !stopped; ++i) {
    for (const auto& g : c.frames(1, 2.0)) {
      if (g.kind() == gyro::FrameKind::ack)
        stopped = std::get<wire::AckFrame>(g.frame).status == wire::kStatusOk;
    }
  }
  ASSERT_TRUE(stopped);
  const auto after = c.frames(1, 0.3);

  // Check: every slot, in order; the model's bias (1.122 deg/s) and white
  // noise (0.070 deg/s per sample at 5 ms, DLPF 98 Hz) in the raw values;
  // nothing after the stop.
  for (std::size_t i = 0; i < rates.size(); ++i) ASSERT_EQ(rates[i].seq, i) << "a slot was skipped";
  double sum = 0, sum2 = 0;
  for (const auto& r : rates) {
    const double dps = r.raw_z / 131.0;
    sum += dps;
    sum2 += dps * dps;
  }
  const double n = static_cast<double>(rates.size());
  const double mean = sum / n;
  const double sd = std::sqrt((sum2 - n * mean * mean) / (n - 1));
  EXPECT_NEAR(mean, 1.122, 0.03);
  EXPECT_GT(sd, 0.04);
  EXPECT_LT(sd, 0.11);
  EXPECT_EQ(papers, requested) << "requests are answered while streaming";
  EXPECT_GE(requested, 5u);
  EXPECT_TRUE(after.empty()) << "a frame after the stop was acknowledged";
  EXPECT_EQ(c.dec.stats().bytes_skipped, 0u);
}

TEST(RigDecoder, ImuStreamAndTemperatureDecodeWithLibgyro) {
  // Setup
  RigSession session("gyro-rig-imu-");
  ASSERT_TRUE(session.rig.started());
  ASSERT_FALSE(session.rig.wait_line("gyro-rig: ready", 20).empty());
  Client c(session.link);
  ASSERT_TRUE(c.ok());

  // Act: every channel every 5 ms (a third of the line at 115200), with a
  // 'T' in the middle of it.
  std::uint8_t cmd[wire::kImuStreamCommandSize];
  wire::encode_imu_stream_command(5000, cmd);
  c.send(cmd, sizeof cmd);
  std::vector<wire::ImuFrame> imu;
  std::vector<wire::TemperatureFrame> temps;
  bool acked = false, asked = false;
  // Until 300 frames and the 'T' answer (or 5000 frames without it). 'T'
  // goes once 150 frames are in: a read may bring a dozen frames at once on
  // a loaded machine, so the count can step over 150.
  while (imu.size() < 300 || (temps.empty() && imu.size() < 5000)) {
    if (imu.size() >= 150 && !asked) {
      c.send(wire::kCommandTemperature);
      asked = true;
    }
    auto got = c.frames(1, 5.0);
    ASSERT_FALSE(got.empty()) << "the stream stalled after " << imu.size() << " frames";
    for (const auto& g : got) {
      if (const auto* a = std::get_if<wire::AckFrame>(&g.frame)) {
        acked = a->command == wire::kCommandImuStream && a->status == wire::kStatusOk;
      } else if (const auto* m = std::get_if<wire::ImuFrame>(&g.frame)) {
        imu.push_back(*m);
      } else if (const auto* t = std::get_if<wire::TemperatureFrame>(&g.frame)) {
        temps.push_back(*t);
      }
    }
  }
  wire::encode_imu_stream_command(0, cmd);
  c.send(cmd, sizeof cmd);

  // Check: every slot in order, the model's gravity and Z bias, the die at
  // its default 25.3 C in the frames and in the 'T' answer.
  ASSERT_TRUE(acked);
  for (std::size_t i = 0; i < imu.size(); ++i) ASSERT_EQ(imu[i].seq, i) << "a slot was skipped";
  double az = 0, gz = 0;
  for (const auto& m : imu) {
    az += m.accel[2];
    gz += m.gyro[2];
    EXPECT_NEAR(m.temp_raw / 340.0 + 36.53, 25.3, 0.01);
  }
  EXPECT_NEAR(az / static_cast<double>(imu.size()) / 16384.0, 1.0, 0.002);
  EXPECT_NEAR(gz / static_cast<double>(imu.size()) / 131.0, 1.122, 0.03);
  if (temps.size() != 1u) {  // what each side saw, to tell a lost byte from a lost frame
    const auto& st = c.dec.stats();
    const std::size_t sent = c.sent, received = c.received;
    session.rig.stop();
    ADD_FAILURE() << "decoder: skipped " << st.bytes_skipped << " truncated " << st.truncated << " crc "
                  << st.crc_failures << " acks " << st.count(gyro::FrameKind::ack) << "; sent " << sent
                  << " received " << received << "; " << session.rig.wait_line("gyro-rig: stats", 10);
  }
  ASSERT_EQ(temps.size(), 1u);
  EXPECT_NEAR(temps[0].cal_temp_raw / 340.0 + 36.53, 25.3, 0.01);
  EXPECT_EQ(temps[0].calibrations, 1);
  EXPECT_EQ(temps[0].flags, wire::kFlagStreaming);
  EXPECT_EQ(c.dec.stats().count(gyro::FrameKind::imu), imu.size());
  EXPECT_EQ(c.dec.stats().bytes_skipped, 0u);
}
