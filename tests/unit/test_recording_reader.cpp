// test_recording_reader.cpp: other loggers' recordings (gyro/recording_reader.h):
// the delimiter found in the header row, comments, time units and epochs
// kept exact, rate units, several rate columns, the errors (file:line and
// what was expected), block and batch edges, and the kind of a file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "gyro/imu_log.h"
#include "gyro/recording_reader.h"

namespace {

using gyro::RecordingLayout;
using gyro::RecordingReader;
using gyro::TimeUnit;

struct Table {
  std::vector<double> t;
  std::vector<std::vector<double>> rate;  // per column
};

Table read_all(RecordingReader& r) {
  Table out;
  for (;;) {
    auto b = r.next_batch();
    EXPECT_TRUE(b) << b.error().message;
    if (!b || b->rows() == 0) break;
    out.rate.resize(b->columns);
    for (std::size_t i = 0; i < b->rows(); ++i) {
      out.t.push_back(b->t_s[i]);
      for (std::size_t k = 0; k < b->columns; ++k) out.rate[k].push_back(b->rate_dps(i, k));
    }
  }
  return out;
}

RecordingLayout layout(std::string time, std::vector<std::string> rates, TimeUnit unit = TimeUnit::s,
                       const char* rate_unit = "deg/s") {
  RecordingLayout l;
  l.time_column = std::move(time);
  l.time_unit = unit;
  l.rate_columns = std::move(rates);
  l.rate_unit = *gyro::parse_rate_unit(rate_unit);
  return l;
}

Table read_text(const std::string& text, const RecordingLayout& l, char* delimiter = nullptr) {
  auto r = RecordingReader::from_text("rec.csv", text, l);
  EXPECT_TRUE(r) << r.error().message;
  if (!r) return {};
  if (delimiter != nullptr) *delimiter = r->delimiter();
  return read_all(*r);
}

/// The error next_batch() gives for `text` (after open() succeeds).
std::string row_error(const std::string& text, const RecordingLayout& l) {
  auto r = RecordingReader::from_text("rec.csv", text, l);
  if (!r) return "open failed: " + r.error().message;
  for (;;) {
    auto b = r->next_batch();
    if (!b) {
      auto again = r->next_batch();  // the same error on every later call
      EXPECT_FALSE(again);
      if (!again) {
        EXPECT_EQ(again.error().message, b.error().message);
      }
      return b.error().message;
    }
    if (b->rows() == 0) return "no error";
  }
}

TEST(RecordingReader, TheDelimiterIsFoundInTheHeaderRow) {
  const auto l = layout("t", {"gx", "gy"});
  const std::vector<std::pair<std::string, char>> files{
      {"t,gx,gy\n0,1.5,-2\n0.01,1.25,-2.5\n", ','},
      {"t;gx;gy\n0;1.5;-2\n0.01;1.25;-2.5\n", ';'},
      {"t\tgx\tgy\n0\t1.5\t-2\n0.01\t1.25\t-2.5\n", '\t'},
      {"  t   gx  gy\n 0  1.5 -2  \n0.01\t 1.25   -2.5\r\n", ' '},
      {"t, gx, gy\n0, 1.5, -2\n0.01 ,1.25,  -2.5\n", ','},  // blanks around fields are trimmed
  };
  for (const auto& [text, want] : files) {
    char delim = 0;
    const Table t = read_text(text, l, &delim);
    EXPECT_EQ(delim, want) << text;
    ASSERT_EQ(t.t.size(), 2u) << text;
    EXPECT_EQ(t.t[0], 0.0);
    EXPECT_EQ(t.t[1], 0.01);
    EXPECT_EQ(t.rate[0], (std::vector<double>{1.5, 1.25})) << text;
    EXPECT_EQ(t.rate[1], (std::vector<double>{-2.0, -2.5})) << text;
  }
}

TEST(RecordingReader, CommentsAnywhereAndBlankLinesWithAWarning) {
  auto r = RecordingReader::from_text(
      "rec.csv",
      "# logger v2: a note\n# note: twice\n\n  # indented\n \t\ntime,rate\n# mid comment\n0,1\n\n"
      "  # indented comment\n1,2\n",
      layout("time", {"rate"}));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->info().metadata.empty());
  EXPECT_EQ(r->info().columns, (std::vector<std::string>{"time", "rate"}));
  const Table t = read_all(*r);
  EXPECT_EQ(t.t, (std::vector<double>{0, 1}));
  EXPECT_EQ(t.rate[0], (std::vector<double>{1, 2}));
  ASSERT_EQ(r->warnings().size(), 1u);
  EXPECT_NE(r->warnings()[0].find("rec.csv:3: 3 blank lines"), std::string::npos) << r->warnings()[0];
}

TEST(RecordingReader, RateColumnsComeInTheLayoutsOrderWithNanAsLost) {
  const Table t =
      read_text("gz,t,gx,temp,gy\n3,0,1,25.0,2\nNaN,0.5,nan,25.1,-2\n", layout("t", {"gx", "gy", "gz"}));
  ASSERT_EQ(t.rate.size(), 3u);
  EXPECT_EQ(t.rate[0][0], 1);
  EXPECT_EQ(t.rate[1][0], 2);
  EXPECT_EQ(t.rate[2][0], 3);
  EXPECT_TRUE(std::isnan(t.rate[0][1]));
  EXPECT_EQ(t.rate[1][1], -2);
  EXPECT_TRUE(std::isnan(t.rate[2][1]));
}

TEST(RecordingReader, TimeUnitsFromAnyEpoch) {
  const Table ms = read_text("t,r\n1000,0\n1005,0\n1015.5,0\n", layout("t", {"r"}, TimeUnit::ms));
  EXPECT_EQ(ms.t, (std::vector<double>{0, 0.005, 0.0155}));
  const Table us = read_text("t,r\n123456789,0\n123461789,0\n", layout("t", {"r"}, TimeUnit::us));
  EXPECT_EQ(us.t, (std::vector<double>{0, 0.005}));
  // Unix ns has more digits than a double holds: the steps stay exact to
  // the ns (1.7e18 in a double is 256 ns apart).
  const Table ns = read_text("t,r\n1700000000123456789,0\n1700000000123456790,0\n1700000000128456791,0\n",
                             layout("t", {"r"}, TimeUnit::ns));
  EXPECT_EQ(ns.t, (std::vector<double>{0, 1 / 1e9, 5000002 / 1e9}));
  // Unix seconds with microseconds: the step is 1 us to 1e-15.
  const Table s =
      read_text("t,r\n1700000000.123456,0\n1700000000.123457,0\n1700000001.5,0\n", layout("t", {"r"}));
  ASSERT_EQ(s.t.size(), 3u);
  EXPECT_NEAR(s.t[1], 1e-6, 1e-15);
  EXPECT_NEAR(s.t[2], 1.376544, 1e-15);
  // Exponent notation is a double (what the writer gave), negative times read too.
  const Table e = read_text("t,r\n-1.5,0\n-1,0\n2e0,0\n", layout("t", {"r"}));
  EXPECT_EQ(e.t, (std::vector<double>{0, 0.5, 3.5}));
}

TEST(RecordingReader, RateUnitsBecomeDegreesPerSecond) {
  const Table rad = read_text("t,r\n0,1\n1,-0.5\n", layout("t", {"r"}, TimeUnit::s, "rad/s"));
  EXPECT_DOUBLE_EQ(rad.rate[0][0], 180.0 / std::numbers::pi);
  EXPECT_DOUBLE_EQ(rad.rate[0][1], -90.0 / std::numbers::pi);
  const Table lsb = read_text("t,r\n0,131\n1,-262\n2,7\n", layout("t", {"r"}, TimeUnit::s, "lsb:131"));
  EXPECT_EQ(lsb.rate[0], (std::vector<double>{1.0, -2.0, 7.0 / 131.0}));
}

TEST(RecordingReader, PlainColumnsComeAfterTheRatesAsReadWhateverTheRateUnit) {
  // An IMU stream's die temperature beside rates in rad/s and LSB: one read.
  for (const char* unit : {"rad/s", "lsb:131"}) {
    RecordingLayout l = layout("t", {"gz", "gx"}, TimeUnit::s, unit);
    l.plain_columns = {"temp"};
    const Table t = read_text("t,gx,temp,gz\n0,131,25.5,262\n1,nan,nan,-131\n", l);
    ASSERT_EQ(t.rate.size(), 3u) << unit;
    const double to_dps = std::string(unit) == "rad/s" ? 180.0 / std::numbers::pi : 1.0 / 131.0;
    EXPECT_DOUBLE_EQ(t.rate[0][0], 262 * to_dps) << unit;
    EXPECT_DOUBLE_EQ(t.rate[1][0], 131 * to_dps) << unit;
    EXPECT_EQ(t.rate[2][0], 25.5) << unit;  // as read
    EXPECT_TRUE(std::isnan(t.rate[2][1])) << unit;
  }
  RecordingLayout l = layout("t", {"gx"});
  l.plain_columns = {"temp"};
  EXPECT_EQ(row_error("t,gx,temp\n0,1,hot\n", l),
            "rec.csv:2: column temp: expected a number (a number, or nan for a lost sample), got 'hot'");
  for (const std::vector<std::string>& plain :
       std::vector<std::vector<std::string>>{{"gx"}, {"t"}, {"temp", "temp"}}) {
    l.plain_columns = plain;
    auto r = RecordingReader::from_text("rec.csv", "t,gx,temp\n0,1,2\n", l);
    ASSERT_FALSE(r) << plain.front();
    EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument) << r.error().message;
  }
  l.plain_columns = {"humidity"};
  auto missing = RecordingReader::from_text("rec.csv", "t,gx,temp\n0,1,2\n", l);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::missing_metadata);
}

TEST(RecordingReader, UnitsParseOrSayWhatIsAccepted) {
  EXPECT_EQ(*gyro::parse_time_unit("ns"), TimeUnit::ns);
  EXPECT_EQ(*gyro::parse_time_unit("ms"), TimeUnit::ms);
  auto bad_time = gyro::parse_time_unit("min");
  ASSERT_FALSE(bad_time);
  EXPECT_NE(bad_time.error().message.find("expected s, ms, us or ns"), std::string::npos);
  auto lsb = gyro::parse_rate_unit("lsb:16.4");
  ASSERT_TRUE(lsb);
  EXPECT_EQ(lsb->kind, gyro::RateUnit::Kind::lsb);
  EXPECT_EQ(lsb->lsb_per_dps, 16.4);
  EXPECT_EQ(gyro::rate_unit_name(*lsb), "lsb:16.4");
  for (const char* bad : {"lsb:", "lsb:0", "lsb:-131", "lsb:x", "dps", "deg/h", ""}) {
    auto u = gyro::parse_rate_unit(bad);
    ASSERT_FALSE(u) << bad;
    EXPECT_NE(u.error().message.find("deg/s, rad/s or lsb:SCALE"), std::string::npos) << u.error().message;
  }
}

TEST(RecordingReader, AMissingColumnNamesTheColumnsThatAre) {
  auto r = RecordingReader::from_text("rec.csv", "# c\ntime;gx;gy\n0;1;2\n", layout("time", {"gx", "gz"}));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::missing_metadata);
  EXPECT_EQ(r.error().message, "rec.csv:2: the header row has no column 'gz' (its columns: time, gx, gy)");
  auto t = RecordingReader::from_text("rec.csv", "time;gx\n", layout("t_s", {"gx"}));
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("no column 't_s' (its columns: time, gx)"), std::string::npos);
}

TEST(RecordingReader, TheLayoutIsChecked) {
  for (const auto& l : {layout("t", {}), layout("t", {"t"}), layout("t", {"a", "b", "a"})}) {
    auto r = RecordingReader::from_text("rec.csv", "t,a,b\n0,1,2\n", l);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument) << r.error().message;
  }
}

TEST(RecordingReader, ANonNumericFieldNamesFileLineAndColumn) {
  const auto l = layout("t", {"gx", "gy"});
  EXPECT_EQ(row_error("t,gx,gy\n0,1,2\n0.01,1,zz\n", l),
            "rec.csv:3: column gy: expected a rate in deg/s (a number, or nan for a lost sample), got 'zz'");
  EXPECT_EQ(row_error("t,gx,gy\n0,1,2\n,1,2\n", l).substr(0, 42),
            "rec.csv:3: column t: expected a time in s ");
  // A text column that is not asked for is not looked at.
  const Table ok = read_text("t,label,r\n0,still,1\n1,moved,2\n", layout("t", {"r"}));
  EXPECT_EQ(ok.t.size(), 2u);
}

TEST(RecordingReader, AWrongFieldCountNamesTheLine) {
  const std::string e = row_error("t gx gy\n0 1 2\n1 2\n", layout("t", {"gx", "gy"}));
  EXPECT_EQ(e, "rec.csv:3: expected 3 fields (t, gx, gy), got 2: '1 2'");
  EXPECT_NE(row_error("t;gx\n0;1;2\n", layout("t", {"gx"})).find("rec.csv:2: expected 2 fields"),
            std::string::npos);
}

TEST(RecordingReader, AClockSteppingBackwardsIsAnErrorNamingTheLine) {
  const std::string e = row_error("# c\nt,r\n0,1\n0.01,1\n0.02,1\n0.015,1\n0.03,1\n", layout("t", {"r"}));
  EXPECT_NE(e.find("rec.csv:6: the clock steps backwards"), std::string::npos) << e;
  EXPECT_NE(e.find("from line 5 to this line"), std::string::npos) << e;
  EXPECT_NE(e.find("sort the rows by time"), std::string::npos) << e;
  // Equal timestamps are not backwards (the sampling statistics count them).
  EXPECT_EQ(read_text("t,r\n0,1\n0,1\n1,1\n", layout("t", {"r"})).t.size(), 3u);
  // In ns from a Unix epoch: one ns back is seen.
  const std::string ns =
      row_error("t,r\n1700000000000000002,0\n1700000000000000001,0\n", layout("t", {"r"}, TimeUnit::ns));
  EXPECT_NE(ns.find("rec.csv:3: the clock steps backwards"), std::string::npos) << ns;
}

TEST(RecordingReader, BlockAndBatchEdgesGiveTheSameRows) {
  std::string text = "# a logger's file\nstamp\tx\ty\tz\n";
  for (int i = 0; i < 500; ++i) {
    text += std::to_string(1700000000000000000LL + 2000000LL * i + (i % 7)) + "\t" + std::to_string(i) +
            "\t" + (i % 50 == 0 ? std::string("nan") : std::to_string(-i * 0.25)) + "\t " +
            std::to_string(i % 3) + (i % 2 ? "\r\n" : "\n");
  }
  const auto path =
      std::filesystem::temp_directory_path() / ("gyro-recording-" + std::to_string(::getpid()) + ".tsv");
  { std::ofstream(path, std::ios::binary) << text; }
  const auto l = layout("stamp", {"z", "x", "y"}, TimeUnit::ns, "lsb:4");
  const Table whole = read_text(text, l);
  ASSERT_EQ(whole.t.size(), 500u);
  for (std::size_t i = 0; i < 500; ++i) {
    EXPECT_EQ(whole.t[i], static_cast<double>(2000000 * i + (i % 7)) / 1e9);
    EXPECT_EQ(whole.rate[1][i], static_cast<double>(i) / 4);
  }
  for (std::size_t block : {64u, 100u, 4096u}) {
    for (std::size_t batch : {1u, 7u, 4096u}) {
      gyro::LogReadOptions o;
      o.block_bytes = block;
      o.batch_rows = batch;
      auto r = RecordingReader::open(path, l, o);
      ASSERT_TRUE(r) << r.error().message;
      const Table t = read_all(*r);
      EXPECT_EQ(t.t, whole.t) << block << " " << batch;
      ASSERT_EQ(t.rate.size(), 3u);
      for (std::size_t k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < 500; ++i) {
          const double a = t.rate[k][i], b = whole.rate[k][i];
          EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << k << " " << i;
        }
      }
      EXPECT_EQ(r->rows_read(), 500u);
    }
  }
  std::filesystem::remove(path);
}

TEST(RecordingReader, TheKindOfAFileIsToldByItsHeaderRow) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto pid = std::to_string(::getpid());
  auto kind_of = [&](const std::string& name, const std::string& text) {
    const auto p = dir / (name + pid + ".csv");
    std::ofstream(p, std::ios::binary) << text;
    auto k = gyro::recording_kind(p);
    std::filesystem::remove(p);
    return k;
  };
  EXPECT_EQ(*kind_of("kind-log", "# gyro-drift log v1\n# samples: 1\n# round: 1\nseq,t_s,yaw_deg\n0,0,0\n"),
            gyro::RecordingKind::run_log);
  EXPECT_EQ(*kind_of("kind-rate", "# gyro-drift rate stream v1\nseq,t_s,rate_dps,raw_lsb\n"),
            gyro::RecordingKind::rate_stream);
  EXPECT_EQ(*kind_of("kind-other", "# from a phone\ntime;gx;gy;gz\n0;1;2;3\n"), gyro::RecordingKind::other);
  auto empty = kind_of("kind-empty", "# only a comment\n");
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find(":2: expected the header row"), std::string::npos)
      << empty.error().message;
  auto missing = gyro::recording_kind(dir / "no-such-recording.csv");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::io_error);
}

TEST(RecordingReader, AnImuStreamIsToldByItsMagicLineAndGivesItsColumns) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto pid = std::to_string(::getpid());
  auto head_of = [&](const std::string& name, const std::string& text) {
    const auto p = dir / (name + pid + ".csv");
    std::ofstream(p, std::ios::binary) << text;
    auto h = gyro::read_recording_head(p);
    std::filesystem::remove(p);
    return h;
  };
  const std::string meta = "# interval_us: 1000\n# channels: gx,gy,gz,temp\n";
  auto imu = head_of("kind-imu",
                     std::string(gyro::kImuLogMagic) + "\n" + meta + "seq,t_s,gx_dps,gy_dps,gz_dps,temp_c\n");
  ASSERT_TRUE(imu) << imu.error().message;
  EXPECT_EQ(imu->kind, gyro::RecordingKind::imu_stream);
  EXPECT_EQ(imu->columns, (std::vector<std::string>{"seq", "t_s", "gx_dps", "gy_dps", "gz_dps", "temp_c"}));
  // CRLF line ends and a BOM, as an editor may leave them: still ours.
  auto crlf = head_of("kind-imu-crlf", "\xEF\xBB\xBF# gyro-drift imu stream v1\r\nseq,t_s,gz_dps\r\n");
  ASSERT_TRUE(crlf) << crlf.error().message;
  EXPECT_EQ(crlf->kind, gyro::RecordingKind::imu_stream);
  // Another version is refused, naming file:1 and the version read here.
  auto v2 = head_of("kind-imu-v2", "# gyro-drift imu stream v2\nseq,t_s,gx_dps\n");
  ASSERT_FALSE(v2);
  EXPECT_EQ(v2.error().code, gyro::Errc::parse_error);
  EXPECT_NE(v2.error().message.find("kind-imu-v2" + pid + ".csv:1: unsupported imu stream version"),
            std::string::npos)
      << v2.error().message;
  EXPECT_NE(v2.error().message.find("'# gyro-drift imu stream v1'"), std::string::npos) << v2.error().message;
  // The magic anywhere but line 1 is a comment; the columns decide.
  auto late = head_of("kind-imu-late", "# note\n# gyro-drift imu stream v1\nt_s,gx_dps\n");
  ASSERT_TRUE(late) << late.error().message;
  EXPECT_EQ(late->kind, gyro::RecordingKind::other);
  // The IMU magic is checked before the columns: a rate_dps column does not make it a rate stream.
  auto both = head_of("kind-imu-rate", "# gyro-drift imu stream v1\nseq,t_s,rate_dps\n");
  ASSERT_TRUE(both) << both.error().message;
  EXPECT_EQ(both->kind, gyro::RecordingKind::imu_stream);
  // recording_kind agrees.
  const auto p = dir / ("kind-imu-k" + pid + ".csv");
  std::ofstream(p, std::ios::binary) << "# gyro-drift imu stream v1\nseq,t_s,gz_dps\n";
  auto k = gyro::recording_kind(p);
  std::filesystem::remove(p);
  ASSERT_TRUE(k) << k.error().message;
  EXPECT_EQ(*k, gyro::RecordingKind::imu_stream);
}

}  // namespace
