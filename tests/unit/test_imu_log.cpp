// test_imu_log.cpp: the IMU stream, frames -> samples (the seq rules shared
// with the rate stream, every register in its channel) -> file (the columns
// of the chosen channels, the metadata, lost slots, bad arguments, I/O
// failures), and the --channels list.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/imu_log.h"

namespace {

using gyro::ImuChannel;
using gyro::ImuChannels;
using gyro::ImuSample;
using gyro::ImuStreamAssembler;
using gyro::wire::ImuFrame;

// The example of docs/protocol.md: accel (-120, 65, 16390), temp -1700
// (31.53 deg C), gyro (594, 6, 147).
ImuFrame frame(std::uint16_t seq) { return ImuFrame{seq, {-120, 65, 16390}, -1700, {594, 6, 147}}; }

std::vector<ImuSample> feed(ImuStreamAssembler& a, const std::vector<ImuFrame>& frames) {
  std::vector<ImuSample> out;
  for (const auto& f : frames) {
    auto s = a.add(f);
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
}

TEST(ImuChannels, ParsesAListInAnyOrderAndKeepsTheFixedOrder) {
  auto c = ImuChannels::parse("temp,ax,gz");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->list(), "gz,ax,temp");
  EXPECT_TRUE(c->has(ImuChannel::gz));
  EXPECT_FALSE(c->has(ImuChannel::gx));
  auto all = ImuChannels::parse("gx,gy,gz,ax,ay,az,temp");
  ASSERT_TRUE(all);
  EXPECT_EQ(*all, ImuChannels::all());
  EXPECT_EQ(ImuChannels().with(ImuChannel::gz), *ImuChannels::parse("gz"));
}

TEST(ImuChannels, ABadListNamesTheItemAndTheChannelsAllowed) {
  for (const char* bad : {"", "gz,", ",gz", "gz,,ax", "gz,GX", "gz,gz", "gz ,ax", "wz"}) {
    auto c = ImuChannels::parse(bad);
    ASSERT_FALSE(c) << bad;
    EXPECT_EQ(c.error().code, gyro::Errc::invalid_argument);
  }
  EXPECT_NE(ImuChannels::parse("gz,wz").error().message.find("'wz'"), std::string::npos);
  EXPECT_NE(ImuChannels::parse("gz,wz").error().message.find("gx,gy,gz,ax,ay,az,temp"), std::string::npos);
  EXPECT_NE(ImuChannels::parse("gz,gz").error().message.find("twice"), std::string::npos);
}

TEST(ImuStreamAssembler, EveryRegisterGoesToItsChannelAndGapsAreLostSlots) {
  ImuStreamAssembler a(1000);
  const auto s = feed(a, {frame(0), frame(3)});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FALSE(s[0].lost);
  EXPECT_TRUE(s[1].lost);
  EXPECT_TRUE(s[2].lost);
  EXPECT_EQ(s[3].seq, 3u);
  EXPECT_DOUBLE_EQ(s[3].t_s, 0.003);
  const gyro::ImuScale scale;
  EXPECT_EQ(s[0].raw[static_cast<std::size_t>(ImuChannel::gx)], 594);
  EXPECT_EQ(s[0].raw[static_cast<std::size_t>(ImuChannel::ay)], 65);
  EXPECT_EQ(s[0].raw[static_cast<std::size_t>(ImuChannel::temp)], -1700);
  EXPECT_DOUBLE_EQ(s[0].value(ImuChannel::gz, scale), 147.0 / 131.0);
  EXPECT_DOUBLE_EQ(s[0].value(ImuChannel::az, scale), 16390.0 / 16384.0);
  EXPECT_DOUBLE_EQ(s[0].value(ImuChannel::temp, scale), -1700.0 / 340.0 + 36.53);
  EXPECT_TRUE(std::isnan(s[1].value(ImuChannel::gx, scale)));
  EXPECT_EQ(a.received(), 2u);
  EXPECT_EQ(a.lost(), 2u);
}

TEST(ImuStreamAssembler, SeqUnwrapsAndStaleFramesAreDropped) {
  ImuStreamAssembler a(1000);
  feed(a, {frame(65534), frame(65535)});
  const auto s = feed(a, {frame(0), frame(65535)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].seq, 65536u);
  EXPECT_EQ(a.stale(), 1u);
  EXPECT_EQ(a.next_slot(), 65537u);
}

TEST(ImuLogWriter, WritesEveryChannelWithItsUnitAndLostSlotsAsNan) {
  const auto path = temp_path("gyro-imu-log-");
  {
    auto w = gyro::ImuLogWriter::create(path, 1000, ImuChannels::all(), gyro::ImuScale{},
                                        {{"port", "/dev/ttyUSB0"}, {"firmware", "0.1.0"}});
    ASSERT_TRUE(w) << w.error().message;
    ImuStreamAssembler a(1000);
    for (const auto& s : feed(a, {frame(0), frame(2)})) ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->close());
  }
  EXPECT_EQ(read_text(path),
            "# gyro-drift imu stream v1\n"
            "# interval_us: 1000\n"
            "# channels: gx,gy,gz,ax,ay,az,temp\n"
            "# sensitivity_lsb_per_dps: 131\n"
            "# sensitivity_lsb_per_g: 16384\n"
            "# temp_lsb_per_c: 340\n"
            "# temp_offset_c: 36.53\n"
            "# port: /dev/ttyUSB0\n"
            "# firmware: 0.1.0\n"
            "seq,t_s,gx_dps,gy_dps,gz_dps,ax_g,ay_g,az_g,temp_c\n"
            "0,0.000000,4.534351,0.045802,1.122137,-0.007324,0.003967,1.000366,31.530000\n"
            "1,0.001000,nan,nan,nan,nan,nan,nan,nan\n"
            "2,0.002000,4.534351,0.045802,1.122137,-0.007324,0.003967,1.000366,31.530000\n");
  std::filesystem::remove(path);
}

TEST(ImuLogWriter, WritesOnlyTheChosenChannelsWithTheScaleGiven) {
  const auto path = temp_path("gyro-imu-some-");
  {
    auto w =
        gyro::ImuLogWriter::create(path, 2000, *ImuChannels::parse("temp,gx"), gyro::ImuScale{65.5, 16384});
    ASSERT_TRUE(w) << w.error().message;
    ImuStreamAssembler a(2000);
    for (const auto& s : feed(a, {frame(1)})) ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->close());
  }
  const std::string text = read_text(path);
  EXPECT_NE(text.find("# channels: gx,temp\n# sensitivity_lsb_per_dps: 65.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seq,t_s,gx_dps,temp_c\n0,0.000000,nan,nan\n1,0.002000,9.068702,31.530000\n"),
            std::string::npos)
      << text;
  std::filesystem::remove(path);
}

TEST(ImuLogWriter, TheValuesGiveTheRawRegistersBackByRounding) {
  // Six decimals keep one LSB of every channel apart, at the finest scales.
  const gyro::ImuScale scale;
  for (int raw : {-32768, -16385, -1, 0, 1, 3, 16383, 32767}) {
    ImuSample s;
    s.raw.fill(static_cast<std::int16_t>(raw));
    const auto back = [](double v) { return std::lround(std::stod(fmt::format("{:.6f}", v))); };
    EXPECT_EQ(back(s.value(ImuChannel::gx, scale) * scale.lsb_per_dps), raw);
    EXPECT_EQ(back(s.value(ImuChannel::ax, scale) * scale.lsb_per_g), raw);
    EXPECT_EQ(std::lround(
                  (std::stod(fmt::format("{:.6f}", s.value(ImuChannel::temp, scale))) - gyro::kTempOffsetC) *
                  gyro::kTempLsbPerC),
              raw);
  }
}

TEST(ImuLogWriter, RefusesBadArgumentsBeforeCreatingTheFile) {
  const auto path = temp_path("gyro-imu-bad-");
  const auto all = ImuChannels::all();
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 0, all, {}));
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, ImuChannels(), {}));
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, all, gyro::ImuScale{0.0, 16384}));
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, all, gyro::ImuScale{131, std::nan("")}));
  for (const char* key : {"channels", "interval_us", "sensitivity_lsb_per_g", "temp_offset_c", "a:b", ""})
    EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, all, {}, {{key, "1"}})) << key;
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, all, {}, {{"a", "1\r"}}));
  EXPECT_FALSE(gyro::ImuLogWriter::create(path, 1000, all, {}, {{"a", "1"}, {"a", "2"}}));
  EXPECT_FALSE(std::filesystem::exists(path));
  auto missing = gyro::ImuLogWriter::create("/nonexistent-dir/x.csv", 1000, all, {});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::io_error);
}

TEST(ImuLogWriter, ExclusiveCreateRefusesAnExistingFile) {
  const auto path = temp_path("gyro-imu-excl-");
  {
    std::ofstream out(path);
    out << "keep\n";
  }
  auto w = gyro::ImuLogWriter::create(path, 1000, ImuChannels::all(), {}, {}, gyro::CreateMode::exclusive);
  ASSERT_FALSE(w);
  EXPECT_EQ(read_text(path), "keep\n");
  std::filesystem::remove(path);
}

TEST(ImuLogWriter, ADiskFullIsAnErrorOnEveryLaterCall) {
  auto w = gyro::ImuLogWriter::create("/dev/full", 1000, ImuChannels::all(), {});
  ASSERT_TRUE(w) << w.error().message;
  ImuSample s;
  ASSERT_TRUE(w->write(s)) << "buffered";
  auto f = w->flush();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::io_error);
  EXPECT_FALSE(w->write(s));
  EXPECT_FALSE(w->close());
}

TEST(ImuLogWriter, TheRateStreamReaderDoesNotTakeItForARateStream) {
  // gyro-report's rate stream reader must not read an IMU file as one: no
  // rate_dps column, and the missing column says so.
  auto r = gyro::RateLogReader::from_text("imu.csv",
                                          "# gyro-drift imu stream v1\n# interval_us: 1000\n"
                                          "seq,t_s,gz_dps\n0,0,1\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("rate_dps"), std::string::npos) << r.error().message;
}

}  // namespace
