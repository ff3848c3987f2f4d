// test_stream_filter.cpp: the filter a stream file states
// (gyro/stream_filter.h): the bandwidth line, dlpf_cfg alone, none, and
// malformed lines at file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gyro/stream_filter.h"

namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("gyro_stream_filter_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(StreamFilter, ReadsTheBandwidthLineAndTheDlpfSetting) {
  // Setup: the header gyro-capture stream writes.
  const auto p = write("both.csv",
                       "# gyro-drift rate stream v1\n# interval_us: 1000\n# dlpf_cfg: 2\n"
                       "# dlpf_bandwidth_hz: 98\nseq,t_s,rate_dps\n0,0,1\n");
  // Act
  auto f = gyro::read_stream_filter(p);
  // Check
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_TRUE(f->has_value());
  EXPECT_DOUBLE_EQ((*f)->bandwidth_hz, 98.0);
  EXPECT_EQ((*f)->dlpf_cfg, 2);
  EXPECT_FALSE((*f)->bandwidth_from_cfg);
  std::filesystem::remove(p);
}

TEST(StreamFilter, DlpfCfgAloneGivesItsBandwidthAndNoLineGivesNone) {
  // Setup: a header with dlpf_cfg only (and a blank line), and a file whose
  // dlpf line comes after the header row (data, not metadata).
  const auto old = write("cfg.csv", "# interval_us: 5000\n# dlpf_cfg: 0\n\nseq,t_s,rate_dps\n");
  const auto none = write("none.csv", "# a comment\nt_s,rate_dps\n# dlpf_cfg: 2\n0,1\n");
  // Act
  auto f = gyro::read_stream_filter(old);
  auto g = gyro::read_stream_filter(none);
  // Check
  ASSERT_TRUE(f && f->has_value());
  EXPECT_DOUBLE_EQ((*f)->bandwidth_hz, 256.0);
  EXPECT_TRUE((*f)->bandwidth_from_cfg);
  ASSERT_TRUE(g);
  EXPECT_FALSE(g->has_value());
  std::filesystem::remove(old);
  std::filesystem::remove(none);
}

TEST(StreamFilter, MalformedLinesFailAtFileLine) {
  // Setup: a negative bandwidth, a fractional dlpf_cfg, no file.
  const auto bad = write("bad.csv", "# interval_us: 1000\n# dlpf_bandwidth_hz: -3\nt_s,rate_dps\n");
  const auto cfg = write("cfg9.csv", "# dlpf_cfg: 2.5\nt_s,rate_dps\n");
  // Act
  auto f = gyro::read_stream_filter(bad);
  auto g = gyro::read_stream_filter(cfg);
  auto missing =
      gyro::read_stream_filter(std::filesystem::temp_directory_path() / "gyro_stream_filter_absent");
  // Check
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::parse_error);
  EXPECT_NE(f.error().message.find("bad.csv:2: dlpf_bandwidth_hz '-3'"), std::string::npos)
      << f.error().message;
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("cfg9.csv:1: dlpf_cfg '2.5' is not an integer 0..7"), std::string::npos)
      << g.error().message;
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::io_error);
  std::filesystem::remove(bad);
  std::filesystem::remove(cfg);
}

}  // namespace
