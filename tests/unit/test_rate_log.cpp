// test_rate_log.cpp: the raw rate stream, frames -> samples (seq unwrapping,
// lost and stale frames) -> file (format, metadata checks, I/O failures).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/rate_log.h"

namespace {

using gyro::RateSample;
using gyro::RateStreamAssembler;
using gyro::wire::RateFrame;

std::vector<RateSample> feed(RateStreamAssembler& a, const std::vector<RateFrame>& frames) {
  std::vector<RateSample> out;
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

TEST(RateStreamAssembler, ConsecutiveFramesAreSlotsOnTheDeviceTimeBase) {
  RateStreamAssembler a(5000, 131.0);
  const auto s = feed(a, {{0, 131}, {1, -262}, {2, 0}});
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s[k].seq, k);
    EXPECT_DOUBLE_EQ(s[k].t_s, 0.005 * static_cast<double>(k));
    EXPECT_FALSE(s[k].lost);
  }
  EXPECT_DOUBLE_EQ(s[0].rate_dps, 1.0);
  EXPECT_DOUBLE_EQ(s[1].rate_dps, -2.0);
  EXPECT_EQ(s[1].raw_lsb, -262);
  EXPECT_EQ(a.received(), 3u);
  EXPECT_EQ(a.lost(), 0u);
}

TEST(RateStreamAssembler, MissingSlotsBecomeLostSamplesNotAShorterSeries) {
  RateStreamAssembler a(1000, 131.0);
  const auto s = feed(a, {{0, 10}, {1, 11}, {4, 14}, {5, 15}});
  ASSERT_EQ(s.size(), 6u);
  EXPECT_TRUE(s[2].lost && s[3].lost);
  EXPECT_TRUE(std::isnan(s[2].rate_dps));
  EXPECT_DOUBLE_EQ(s[3].t_s, 0.003);
  EXPECT_EQ(s[4].raw_lsb, 14);
  EXPECT_DOUBLE_EQ(s[4].t_s, 0.004);
  EXPECT_EQ(a.lost(), 2u);
  EXPECT_EQ(a.received(), 4u);
}

TEST(RateStreamAssembler, AFirstFrameAfterSlotZeroCountsTheSlotsBefore) {
  RateStreamAssembler a(2000, 131.0);
  const auto s = feed(a, {{3, 7}});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(a.lost(), 3u);
  EXPECT_EQ(s.back().seq, 3u);
}

TEST(RateStreamAssembler, SeqUnwrapsAcross65536) {
  RateStreamAssembler a(1000, 131.0);
  std::vector<RateFrame> frames;
  for (std::uint32_t k = 0; k < 70000; ++k) frames.push_back({static_cast<std::uint16_t>(k & 0xFFFFu), 1});
  const auto s = feed(a, frames);
  ASSERT_EQ(s.size(), 70000u);
  EXPECT_EQ(s.back().seq, 69999u);
  EXPECT_DOUBLE_EQ(s.back().t_s, 69.999);
  EXPECT_EQ(a.lost(), 0u);
  // A gap across the wrap: 65534 -> 2 is 3 lost slots.
  RateStreamAssembler b(1000, 131.0);
  std::vector<RateFrame> wrap;
  for (std::uint32_t k = 0; k <= 65534; ++k) wrap.push_back({static_cast<std::uint16_t>(k), 0});
  wrap.push_back({2, 0});
  const auto t = feed(b, wrap);
  EXPECT_EQ(b.lost(), 3u);
  EXPECT_EQ(t.back().seq, 65538u);
}

TEST(RateStreamAssembler, FramesBehindTheExpectedSlotAreStale) {
  RateStreamAssembler a(1000, 131.0);
  feed(a, {{0, 1}, {1, 2}, {2, 3}});
  EXPECT_TRUE(a.add({2, 99}).empty()) << "a duplicate";
  EXPECT_TRUE(a.add({65000, 99}).empty()) << "behind by 539 slots";
  EXPECT_EQ(a.stale(), 2u);
  const auto s = a.add({3, 4});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].seq, 3u);
  EXPECT_EQ(a.lost(), 0u);
}

TEST(RateLogWriter, WritesTheFormatWithLostSlotsAsNan) {
  const auto path = temp_path("gyro-rate-log-");
  {
    auto w = gyro::RateLogWriter::create(path, 5000, 131.0, {{"port", "/dev/ttyUSB0"}, {"firmware", "0.1.0"}});
    ASSERT_TRUE(w) << w.error().message;
    RateStreamAssembler a(5000, 131.0);
    for (const auto& s : feed(a, {{0, 148}, {2, -131}})) ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->close());
  }
  EXPECT_EQ(read_text(path),
            "# gyro-drift rate stream v1\n"
            "# interval_us: 5000\n"
            "# sensitivity_lsb_per_dps: 131\n"
            "# port: /dev/ttyUSB0\n"
            "# firmware: 0.1.0\n"
            "seq,t_s,rate_dps,raw_lsb\n"
            "0,0.000000,1.129771,148\n"
            "1,0.005000,nan,nan\n"
            "2,0.010000,-1.000000,-131\n");
  std::filesystem::remove(path);
}

TEST(RateLogWriter, RefusesBadArgumentsBeforeCreatingTheFile) {
  const auto path = temp_path("gyro-rate-bad-");
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 0, 131.0));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 0.0));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, std::nan("")));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"interval_us", "1"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a:b", "1"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a", "1\n2"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a", "1"}, {"a", "2"}}));
  EXPECT_FALSE(std::filesystem::exists(path));
  auto missing = gyro::RateLogWriter::create("/nonexistent-dir/x.csv", 5000, 131.0);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::io_error);
  EXPECT_NE(missing.error().message.find("/nonexistent-dir/x.csv"), std::string::npos);
}

TEST(RateLogWriter, ExclusiveCreateRefusesAnExistingFile) {
  const auto path = temp_path("gyro-rate-excl-");
  {
    std::ofstream out(path);
    out << "keep\n";
  }
  auto w = gyro::RateLogWriter::create(path, 5000, 131.0, {}, gyro::CreateMode::exclusive);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::io_error);
  EXPECT_EQ(read_text(path), "keep\n");
  std::filesystem::remove(path);
}

TEST(RateLogWriter, ADiskFullIsAnErrorOnEveryLaterCall) {
  auto w = gyro::RateLogWriter::create("/dev/full", 1000, 131.0);
  ASSERT_TRUE(w) << w.error().message;
  RateSample s;
  ASSERT_TRUE(w->write(s)) << "buffered";
  auto f = w->flush();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::io_error);
  EXPECT_FALSE(w->write(s));
  EXPECT_FALSE(w->close());
}

}  // namespace
