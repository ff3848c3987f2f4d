// test_log_reserved.cpp: LogWriter's reserved metadata (a value known only
// at the end of a run, overwritten in place): the initial value and its
// padding, the value filled in after rows were written, what the reader
// sees in both cases, and the checks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gyro/log.h"

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
}

const std::vector<gyro::ReservedMetadata> kTemps{{"temp_c_start", "unknown", 8},
                                                 {"temp_c_end", "unknown", 8}};

TEST(LogReserved, WrittenWithTheInitialValueAndFilledInPlaceAfterTheRows) {
  const auto path = temp_path("gyro-log-reserved-");
  auto w = gyro::LogWriter::create(path, 10, 1, {{"port", "/dev/ttyUSB0"}}, {}, gyro::CreateMode::truncate,
                                   kTemps);
  ASSERT_TRUE(w) << w.error().message;
  ASSERT_TRUE(w->write_row(0, 0.0, 0.0));
  ASSERT_TRUE(w->flush(true));
  {
    // A log cut here (a .partial) reads the initial value.
    auto r = gyro::LogReader::open(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->info().get("temp_c_end"), "unknown");
  }
  ASSERT_TRUE(w->write_row(1, 0.015, 0.001));  // still in the buffer: pushed out first
  ASSERT_TRUE(w->fill_reserved("temp_c_start", "31.53"));
  ASSERT_TRUE(w->fill_reserved("temp_c_end", "-5.20"));
  ASSERT_TRUE(w->write_row(2, 0.030, 0.002));
  ASSERT_TRUE(w->close());
  EXPECT_EQ(read_text(path),
            "# gyro-drift log v1\n"
            "# samples: 10\n"
            "# round: 1\n"
            "# port: /dev/ttyUSB0\n"
            "# temp_c_start: 31.53   \n"
            "# temp_c_end: -5.20   \n"
            "seq,t_s,yaw_deg\n"
            "0,0.000000,0.000000\n"
            "1,0.015000,0.001000\n"
            "2,0.030000,0.002000\n");
  auto r = gyro::LogReader::open(path);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->info().get("temp_c_start"), "31.53");
  EXPECT_EQ(r->info().get("temp_c_end"), "-5.20");
  auto rows = r->next_batch();
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 3u);
  std::filesystem::remove(path);
}

TEST(LogReserved, BadReservedEntriesAndValuesAreRefused) {
  const auto path = temp_path("gyro-log-reserved-bad-");
  using R = gyro::ReservedMetadata;
  const auto create = [&](std::vector<R> r, std::vector<std::pair<std::string, std::string>> extra = {}) {
    return gyro::LogWriter::create(path, 10, 1, extra, {}, gyro::CreateMode::truncate, r);
  };
  EXPECT_FALSE(create({{"", "x", 4}}));
  EXPECT_FALSE(create({{"a:b", "x", 4}}));
  EXPECT_FALSE(create({{"round", "x", 4}}));
  EXPECT_FALSE(create({{"t", "x", 4}}, {{"t", "1"}})) << "a key twice across both lists";
  EXPECT_FALSE(create({{"t", "x", 4}, {"t", "y", 4}}));
  EXPECT_FALSE(create({{"t", "toolong", 4}}));
  EXPECT_FALSE(create({{"t", "", 4}}));
  EXPECT_FALSE(create({{"t", " x", 4}}));
  EXPECT_FALSE(create({{"t", "x", 0}}));
  EXPECT_FALSE(create({{"t", "x", 65}}));
  auto w = create({{"t", "unknown", 8}});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_FALSE(w->fill_reserved("other", "1"));
  EXPECT_FALSE(w->fill_reserved("t", "123456789"));
  EXPECT_FALSE(w->fill_reserved("t", ""));
  EXPECT_FALSE(w->fill_reserved("t", "1\n"));
  EXPECT_FALSE(w->fill_reserved("t", " 1"));
  EXPECT_TRUE(w->fill_reserved("t", "12345678"));
  ASSERT_TRUE(w->close());
  EXPECT_NE(read_text(path).find("# t: 12345678\nseq,"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(LogReserved, AFailedWriteIsKeptForEveryLaterCall) {
  auto w = gyro::LogWriter::create("/dev/full", 10, 1, {}, {}, gyro::CreateMode::truncate, kTemps);
  ASSERT_TRUE(w) << w.error().message;
  auto f = w->fill_reserved("temp_c_end", "30.00");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::io_error);
  EXPECT_FALSE(w->write_row(0, 0.0, 0.0));
  EXPECT_FALSE(w->close());
}

}  // namespace
