// test_rounds_reader.cpp: the --rounds table (gyro/rounds_reader.h): columns
// in any order, comments and blank lines, trimmed fields, CRLF, and every
// error with its file:line and message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gyro/rounds_reader.h"

namespace {

gyro::Result<std::vector<gyro::RunFit>> parse(const std::string& text) {
  std::istringstream in(text);
  return gyro::read_rounds(in, "r.csv");
}

std::string error_of(const std::string& text) {
  auto r = parse(text);
  EXPECT_FALSE(r);
  return r ? std::string("(read)") : r.error().message;
}

const std::string kHeader = "samples,round,intercept_deg,slope_deg_per_s,r2\n";

TEST(RoundsReader, ColumnsInAnyOrderCommentsBlanksAndTrimmedFields) {
  auto r = parse(
      "# the paper's rounds\n"
      "\n"
      " r2 ,slope_deg_per_s,\tnote,round,samples,intercept_deg\r\n"
      "0.5, 0.25 ,first,1,10,-0.125\r\n"
      "# between rows\n"
      "\n"
      "0.75,6.25e-2,,+2,10,+1.5\n"
      "1,0,last,3,1000,0");  // no final newline
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 3u);
  const auto& a = (*r)[0];
  EXPECT_EQ(a.samples, 10);
  EXPECT_EQ(a.round, 1);
  EXPECT_EQ(a.intercept_deg, -0.125);
  EXPECT_EQ(a.slope_dps, 0.25);
  EXPECT_EQ(a.r2, 0.5);
  EXPECT_FALSE(a.points);
  EXPECT_EQ(a.source, "r.csv:4");
  EXPECT_EQ((*r)[1].round, 2);
  EXPECT_EQ((*r)[1].slope_dps, 0.0625);
  EXPECT_EQ((*r)[1].intercept_deg, 1.5);
  EXPECT_EQ((*r)[1].source, "r.csv:7");
  EXPECT_EQ((*r)[2].samples, 1000);
  EXPECT_EQ((*r)[2].source, "r.csv:8");
}

TEST(RoundsReader, HeaderErrorsNameTheLine) {
  auto r = parse("# only comments\n\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::parse_error);
  EXPECT_EQ(r.error().message,
            "r.csv:3: expected a header row (samples,round,intercept_deg,slope_deg_per_s,r2), got the end of "
            "the file");
  r = parse("# c\nsamples,round,intercept_deg,r2\n10,1,0,1\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::missing_metadata);
  EXPECT_EQ(r.error().message,
            "r.csv:2: header row has no column 'slope_deg_per_s' (needs samples, round, intercept_deg, "
            "slope_deg_per_s, r2)");
  // A semicolon file is one column to a comma splitter: the first name is missing.
  EXPECT_EQ(error_of("samples;round;intercept_deg;slope_deg_per_s;r2\n"),
            "r.csv:1: header row has no column 'samples' (needs samples, round, intercept_deg, "
            "slope_deg_per_s, r2)");
  std::string text = "# c\n";
  text += kHeader;
  text += "# no rows\n";
  r = parse(text);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(r.error().message, "r.csv: no rounds after the header row");
}

TEST(RoundsReader, RowErrorsNameLineColumnAndField) {
  const std::string& h = kHeader;
  EXPECT_EQ(error_of(h + "10,1,0,0,1\n10,2,0,0\n"), "r.csv:3: expected 5 fields, got 4: '10,2,0,0'");
  EXPECT_EQ(error_of(h + "10,1,0,0,1,9\n"), "r.csv:2: expected 5 fields, got 6: '10,1,0,0,1,9'");
  EXPECT_EQ(error_of(h + "10,0,0,0,0\n"), "r.csv:2: column round: expected an integer >= 1, got '0'");
  EXPECT_EQ(error_of(h + "1.5,1,0,0,0\n"), "r.csv:2: column samples: expected an integer >= 1, got '1.5'");
  EXPECT_EQ(error_of(h + ",1,0,0,0\n"), "r.csv:2: column samples: expected an integer >= 1, got ''");
  EXPECT_EQ(error_of(h + "10,1,abc,0,0\n"), "r.csv:2: column intercept_deg: expected a number, got 'abc'");
  EXPECT_EQ(error_of(h + "10,1,0,inf,0\n"), "r.csv:2: column slope_deg_per_s: expected a number, got 'inf'");
  EXPECT_EQ(error_of(h + "10,1,0,0,nan\n"), "r.csv:2: column r2: expected a number, got 'nan'");
  EXPECT_EQ(error_of(h + "10,1,0,0,1e999\n"), "r.csv:2: column r2: expected a number, got '1e999'");
  EXPECT_EQ(error_of(h + "10,1,0,0,++1\n"), "r.csv:2: column r2: expected a number, got '++1'");
}

TEST(RoundsReader, FilesByPath) {
  const auto dir = std::filesystem::temp_directory_path() / ("gyro-rounds-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / "rounds.csv";
  { std::ofstream(p, std::ios::binary) << kHeader << "50,1,0.5,0.01,0.9\n"; }
  auto r = gyro::read_rounds(p);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0].source, p.generic_string() + ":2");
  const auto missing = dir / "missing.csv";
  r = gyro::read_rounds(missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::io_error);
  EXPECT_EQ(r.error().message, missing.generic_string() + ": cannot open");
  std::filesystem::remove_all(dir);
}

}  // namespace
